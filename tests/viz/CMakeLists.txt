# Tests of viz/ (ferry_add_test). EGL tests skip, not fail, when headless EGL cannot start.
ferry_add_test(viz_renderer_test SOURCES renderer_test.cc viz_test_support.cc LIBS ferry::viz)
ferry_add_test(viz_figures_test SOURCES figures_test.cc viz_test_support.cc LIBS ferry::viz ferry::scenario opencv_core opencv_imgproc opencv_videoio)
ferry_add_test(viz_ts_graph_test SOURCES ts_graph_test.cc viz_test_support.cc LIBS ferry::viz ferry::ltl)
