gearsim_add_library(gearsim_scenario
  SOURCES controller_loader.cc loop_model.cc maglev_descriptor.cc plant_descriptor.cc scenario.cc
          maglev_loader.cc scenario_loader.cc scenario_record.cc schema.cc section_loaders.cc
          servo_descriptor.cc servo_loader.cc yaml_document.cc yaml_reader.cc
  DEPS gearsim_core gearsim_controllers gearsim_models yaml-cpp fmt::fmt)
