/* Placeholder until the subcommand lands. */
#include "cli.h"

int cmd_report(int argc, char **argv)
{
    (void)argc;
    return cli_error("%s: not implemented yet", argv[0]);
}
