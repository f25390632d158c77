/* libFuzzer target: raw doubles as the system's parameters. The input is
 * the 12 fields of slew_system as native doubles (96 bytes, in the
 * struct's order: length, EI, rho, Kt, Kb, Ra, Im, cv, gear_ratio,
 * hub_inertia, Kp, Kv), then one byte each for the mode count (1..4), the
 * model kinds (a bit mask over slew_model_kind, 0 meaning all) and the
 * profile. Every double is possible here (NaN, inf, subnormal, negative
 * zero): slew_system_check must refuse what the numerics cannot take. */
#include <stdint.h>
#include <string.h>

#include "pipeline.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { NFIELDS = 12, NEED = NFIELDS * sizeof(double) + 3 };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < NEED)
        return 0;
    double f[NFIELDS];
    memcpy(f, data, sizeof f);
    slew_system sys = {
        .length = f[0], .EI = f[1], .rho = f[2], .Kt = f[3], .Kb = f[4],
        .Ra = f[5], .Im = f[6], .cv = f[7], .gear_ratio = f[8],
        .hub_inertia = f[9], .Kp = f[10], .Kv = f[11],
    };
    const uint8_t *tail = data + sizeof f;
    size_t modes = 1 + tail[0] % 4;
    unsigned kinds = tail[1] & ((1u << SLEW_MODEL_COUNT_) - 1);
    if (!kinds)
        kinds = (1u << SLEW_MODEL_COUNT_) - 1;
    slew_profile_kind profile =
        (slew_profile_kind)(tail[2] % SLEW_PROFILE_COUNT_);
    fuzz_pipeline(&sys, modes, kinds, profile);
    return 0;
}
