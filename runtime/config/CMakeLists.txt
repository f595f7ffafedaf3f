# insd_config: parses the service configuration and validates every table against declared
# OptionSpec tables (the runtime's own and each plugin's); also renders --describe.
insd_add_library(insd_config
  SOURCES src/issue.cpp src/validate.cpp src/value_text.cpp src/describe.cpp
          src/runtime_options.cpp src/service_config.cpp
  LIBS insd_loader)
target_include_directories(insd_config PRIVATE src)
