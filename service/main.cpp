// `jampacker` entry point: dispatches subcommands. Filled in by the CLI work.
int main() { return 1; }
