#pragma once
// Left in sim/ itself, outside every stage.
