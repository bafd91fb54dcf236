swimcont_add_model(swimcont_model_nlink NAME nlink SOURCES nlink_plugin.cpp)
