gearsim_add_library(gearsim_scenario
  SOURCES controller_descriptor.cc controller_loader.cc loop_model.cc lti_descriptors.cc
          maglev_descriptor.cc maglev_loader.cc pid_descriptor.cc plant_descriptor.cc
          record_values.cc scenario.cc scenario_loader.cc scenario_record.cc schema.cc
          section_loaders.cc servo_descriptor.cc servo_loader.cc state_feedback_descriptor.cc
          yaml_document.cc yaml_reader.cc
  DEPS gearsim_core gearsim_controllers gearsim_models yaml-cpp fmt::fmt)
