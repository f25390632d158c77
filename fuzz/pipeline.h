/* The library pipeline the fuzz targets drive: one system through derive,
 * every model kind, poles, frequency responses, a short simulation, the
 * exact poles and responses. Aborts (__builtin_trap) on any result that
 * breaks the library's contract; the sanitizers report the rest. */
#ifndef SLEW_FUZZ_PIPELINE_H
#define SLEW_FUZZ_PIPELINE_H

#include <stddef.h>

#include "slew_io.h"

/* A status message: non-empty, one line (no '\n' or '\r' at all: the
 * caller adds the newline). Traps otherwise. */
void fuzz_check_message(const char *msg);

/* Runs sys (which may be anything: the library must refuse bad values)
 * through the pipeline with `modes` basis modes (kept small by the caller),
 * for the model kinds whose bit is set in kinds (bit k: slew_model_kind k),
 * the profile `profile` in the simulation. */
void fuzz_pipeline(const slew_system *sys, size_t modes, unsigned kinds,
                   slew_profile_kind profile);

#endif
