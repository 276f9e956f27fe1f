# benchmarks added by bench/*.cpp
