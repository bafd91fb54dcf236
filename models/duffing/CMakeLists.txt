swimcont_add_model(swimcont_model_duffing NAME duffing SOURCES duffing.cpp)
