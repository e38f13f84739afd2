foothold_add_library(learn
  SOURCES label_group.cc pairwise_accuracy.cc ranking_svm.cc
  DEPS foothold::cost
  PRIVATE_DEPS dlib::dlib)
foothold_add_test(learn_test
  SOURCES test/label_group_test.cc test/pairwise_accuracy_test.cc test/ranking_svm_test.cc
          test/learn_cli_test.cc
  DEPS foothold::learn)
