/* libFuzzer target: the input bytes are a system file. It is parsed from
 * memory (slew_system_parse, the reader of slew_system_load), and what
 * loads goes through the whole pipeline (pipeline.c) with 2 modes, every
 * model kind and a cycloidal maneuver. A failure must come with exactly
 * one non-empty line of message; a success with none. */
#include <stddef.h>
#include <stdint.h>

#include "pipeline.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    slew_system sys;
    char msg[512];
    slew_status st = slew_system_parse((const char *)data, size, "fuzz.ini",
                                       &sys, msg, sizeof msg);
    if (st != SLEW_OK) {
        fuzz_check_message(msg);
        return 0;
    }
    if (msg[0])
        __builtin_trap();
    fuzz_pipeline(&sys, 2, (1u << SLEW_MODEL_KIND_COUNT) - 1,
                  SLEW_PROFILE_CYCLOIDAL);
    return 0;
}
