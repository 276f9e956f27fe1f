// gdmr command line: see docs/CLI.md. (Being written: switch parsing lands in cli_options.cpp.)
int main() { return 0; }
