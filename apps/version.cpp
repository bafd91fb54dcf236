namespace swimcont { const char* version() { return SWIMCONT_VERSION; } }
