draftlab_library(stats
  SOURCES src/dataset.cpp src/normality.cpp src/glm.cpp src/paired_t.cpp src/regression.cpp
          src/measured.cpp src/measured_dataset.cpp src/replicate_noise.cpp src/prediction_table.cpp src/render_json.cpp src/render_text.cpp
  DEPS draftlab::core Eigen3::Eigen Boost::headers)
