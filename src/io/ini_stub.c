/* Placeholder until src/io/ini.c lands (then delete this file). */
#include <stdio.h>
#include "slew.h"
slew_status slew_system_load(const char *path, slew_system *sys, char *msg, size_t msglen)
{
    (void)sys;
    snprintf(msg, msglen, "%s: system files are not supported yet", path);
    return SLEW_ERR_UNSUPPORTED;
}
void slew_system_default(slew_system *sys) { (void)sys; }
