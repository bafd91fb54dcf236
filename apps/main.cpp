// swimcont: the command line (apps/command.hpp lists the commands and the exit statuses).
#include "apps/command.hpp"

int main(int argc, char** argv) { return swimcont::app::swimcont_main(argc, argv); }
