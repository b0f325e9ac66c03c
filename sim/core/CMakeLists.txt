gearsim_add_library(gearsim_core SOURCES errors.cc DEPS fmt::fmt)
