gearsim_add_library(gearsim_core SOURCES errors.cc memory.cc DEPS fmt::fmt)
