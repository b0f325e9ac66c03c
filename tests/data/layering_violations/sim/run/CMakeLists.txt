# Links nothing: the check must notice that sim/run includes sim/core.
