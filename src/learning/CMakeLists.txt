# Learning the cost (Section 5): expert-ordered groups, the ranking SVM (dlib) and pairwise
# accuracy, the synthetic expert (one function per rule) and the training groups it orders; the
# label page for a human expert in label/ (its own target: it needs a web server).
foothold_add_library(learning
  SOURCES
    label_group.cc
    pairwise_accuracy.cc
    ranking_svm.cc
    training_groups.cc
    synthetic_expert.cc
    expert_labeling.cc
    expert_study.cc
  DEPS foothold::planning foothold::terrain
  PRIVATE_DEPS dlib::dlib)
foothold_add_test(learning_test
  SOURCES
    test/label_group_test.cc
    test/pairwise_accuracy_test.cc
    test/ranking_svm_test.cc
    test/synthetic_expert_test.cc
    test/training_groups_test.cc
    test/expert_study_test.cc
  DEPS foothold::learning foothold::terrain nlohmann_json::nlohmann_json)
if(FOOTHOLD_WITH_LABEL)
  add_subdirectory(label)
endif()
