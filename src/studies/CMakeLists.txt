# The studies the program runs end to end: the stages `foothold demo` and `foothold reproduce`
# share (the learning stage on the training terrain, Section 5; the selection in front of the
# wooden step, Section 6.2; their figures and report sections).
foothold_add_library(studies
  SOURCES pipeline.cc
  DEPS foothold::simulation foothold::learning foothold::output nlohmann_json::nlohmann_json)
