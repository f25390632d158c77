/* Output files and figures of the command-line program: the safe output
 * files and the gnuplot figures of libslew_io (slew_outfile_*,
 * slew_figures_*; their rules are slew_io.h's) with their messages
 * printed, and the check that two outputs (or an output and the input) of
 * one command are not the same file. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* 0 when ok, else -1 after the library's line msg. */
static int said(int ok, const char *msg)
{
    return ok ? 0 : (cli_error("%s", msg), -1);
}

int cli_file_open(cli_file *f, const char *path)
{
    char msg[1024];
    memset(f, 0, sizeof *f);
    f->fp = slew_outfile_open(path, &f->o, msg, sizeof msg);
    f->path = f->fp && path && strcmp(path, "-") != 0 ? path : NULL;
    return said(f->fp != NULL, msg);
}

int cli_file_open_named(cli_file *f, const char *path, const char **tmp)
{
    char msg[1024];
    memset(f, 0, sizeof *f);
    *tmp = slew_outfile_open_named(path, "", 0, &f->o, msg, sizeof msg);
    f->path = *tmp ? path : NULL;
    return said(*tmp != NULL, msg);
}

void cli_file_discard(cli_file *f)
{
    slew_outfile_abort(f->o);
    memset(f, 0, sizeof *f);
}

int cli_file_close(cli_file *f)
{
    char msg[1024];
    slew_status st = slew_outfile_commit(f->o, msg, sizeof msg);
    memset(f, 0, sizeof *f);
    return said(st == SLEW_OK, msg);
}

/* ------------------------------------------------------------------ */
/* Outputs claimed by one command                                       */
/* ------------------------------------------------------------------ */

typedef struct {
    char role[16]; /* "-o", "--plot", "SYSTEM" */
    char *name;
} claim;
static claim claims[4];
static size_t nclaims;
static char claim_cmd[32];

void cli_claims_reset(void)
{
    for (size_t i = 0; i < nclaims; i++)
        free(claims[i].name);
    nclaims = 0;
}

int cli_claim(const char *cmd, const char *role, const char *path)
{
    if (cmd)
        snprintf(claim_cmd, sizeof claim_cmd, "%s", cmd);
    /* A name that is no file of its own (a terminal, /dev/null) or that
     * cannot be resolved is the same as nothing, not even itself. */
    if (!path || strcmp(path, "-") == 0 || !slew_file_same(path, path))
        return 0;
    int input = strcmp(role, "SYSTEM") == 0;
    for (size_t i = 0; i < nclaims; i++) {
        if (strcmp(claims[i].role, role) == 0 ||
            !slew_file_same(claims[i].name, path))
            continue;
        int other_input = strcmp(claims[i].role, "SYSTEM") == 0;
        if (input || other_input)
            cli_error("%s%s%s '%s' is the SYSTEM file being read; refusing "
                      "to overwrite it",
                      claim_cmd, *claim_cmd ? ": " : "",
                      input ? claims[i].role : role,
                      input ? claims[i].name : path);
        else
            cli_error("%s%s%s '%s' and %s '%s' are the same file", claim_cmd,
                      *claim_cmd ? ": " : "", claims[i].role, claims[i].name,
                      role, path);
        return -1;
    }
    /* The same option given again replaces its earlier value. */
    size_t k = 0;
    while (k < nclaims && strcmp(claims[k].role, role) != 0)
        k++;
    if (k == sizeof claims / sizeof claims[0])
        return 0;
    if (k < nclaims)
        free(claims[k].name);
    else
        nclaims++;
    snprintf(claims[k].role, sizeof claims[k].role, "%s", role);
    claims[k].name = strdup(path);
    return 0;
}

/* ------------------------------------------------------------------ */
/* Plots                                                                */
/* ------------------------------------------------------------------ */

/* The library's line; a bad figure name (SLEW_ERR_ARG) is --plot's. */
static int plot_said(slew_status st, const char *msg)
{
    if (st == SLEW_ERR_ARG)
        return cli_error("--plot: %s", msg), -1;
    return said(st == SLEW_OK, msg);
}

int cli_plot_check(const char *path)
{
    char msg[1024];
    return plot_said(slew_figure_check(path, msg, sizeof msg), msg);
}

int cli_plot_open(cli_plot *p, const char *path)
{
    char msg[1024];
    memset(p, 0, sizeof *p);
    slew_status st = slew_figures_open(path, &p->figs, msg, sizeof msg);
    p->gp = slew_figures_gnuplot(p->figs);
    return plot_said(st, msg);
}

int cli_plot_next(cli_plot *p, const char *path)
{
    char msg[1024];
    return plot_said(slew_figures_next(p->figs, path, msg, sizeof msg), msg);
}

int cli_plot_close(cli_plot *p)
{
    char msg[1024];
    size_t drawn;
    slew_status st = slew_figures_close(p->figs, &drawn, msg, sizeof msg);
    memset(p, 0, sizeof *p);
    p->drawn = drawn;
    return plot_said(st, msg);
}

int cli_plot_with(const char *path, cli_plot_draw draw, const void *result)
{
    char msg[1024];
    return plot_said(slew_figure_write(path, draw, result, msg, sizeof msg),
                     msg);
}
