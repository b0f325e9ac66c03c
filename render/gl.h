#pragma once
// OpenGL with the core-profile prototypes; libOSMesa exports every GL entry point itself.

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
