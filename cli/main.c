/* slew: command-line client of libslew. Dispatches to one file per
 * subcommand; no physics here. main() itself is in entry.c, so that the
 * fuzz target (fuzz/fuzz_cli.c) can link everything else. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"eigen", cmd_eigen, "eigenvalues and modal quantities of the beam"},
    {"table2", cmd_table2, "the paper's Table 2, recomputed and checked"},
    {"modes", cmd_modes, "mode shapes on a grid (Fig. 4)"},
    {"slope", cmd_slope, "hub slope of mode 1 against kL/EI (Fig. 6)"},
    {"info", cmd_info, "derived quantities of a system"},
    {"model", cmd_model, "matrices and state space of a model"},
    {"poles", cmd_poles, "closed-loop poles of a model or the exact system"},
    {"bode", cmd_bode, "frequency responses, exact and truncated"},
    {"compare", cmd_compare, "every truncated model against the exact one"},
    {"step", cmd_step, "slew maneuvers in time"},
    {"sim", cmd_sim, "nonlinear simulation: friction, limits, backlash"},
    {"friction-map", cmd_friction_map, "tip vibration against hub friction"},
    {"report", cmd_report, "the main job: a report for one system"},
    {"locus", cmd_locus, "root loci of the exact system and the models"},
    {"fit", cmd_fit, "calibrates a system file to a measured response"},
    {"shape", cmd_shape, "input shapers from the exact poles"},
    {"sweep", cmd_sweep, "parameter studies on threads and shards"},
    {"sweep-merge", cmd_sweep_merge, "joins the shards of a sweep"},
    {"bench", cmd_bench, "benchmarks: 'bench eigen', 'bench step', 'bench locus', 'bench sim'"},
};

static void usage(FILE *fp)
{
    fputs("usage: slew COMMAND [OPTIONS]   (slew COMMAND --help for more)\n\n"
          "Modeling and simulation of the slewing control of a flexible "
          "beam\n(Garcia & Inman). Commands:\n",
          fp);
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(fp, "  %-9s %s\n", commands[i].name, commands[i].summary);
    fputs("\n  --version  print the version\n  --help     this text\n", fp);
}

int slew_main(int argc, char **argv)
{
    if (argc < 2) /* an error is one line; the usage is for --help */
        return cli_error("no command given (usage: slew COMMAND [OPTIONS]; "
                         "see 'slew --help')");
    const char *name = argv[1];
    if (strcmp(name, "--version") == 0 || strcmp(name, "-V") == 0) {
        printf("slew %s\n", SLEW_VERSION);
        return CLI_EXIT_OK;
    }
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0 ||
        strcmp(name, "help") == 0) {
        usage(stdout);
        return CLI_EXIT_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(name, commands[i].name) == 0)
            return commands[i].run(argc - 1, argv + 1);
    return cli_error("unknown command '%s' (see 'slew --help')", name);
}
