/* libFuzzer target: raw doubles as the system's parameters. The input is
 * the 12 fields of slew_system as native doubles (96 bytes, in the
 * struct's order: length, EI, rho, Kt, Kb, Ra, Im, cv, gear_ratio,
 * hub_inertia, Kp, Kv), then one byte each for the mode count (1..4), the
 * model kinds (a bit mask over slew_model_kind, 0 meaning all) and the
 * profile; an input of at least 72 more bytes sets the rig's 9 fields as
 * well (payload_mass .. thickness, the struct's order). Every double is possible here (NaN, inf, subnormal, negative
 * zero): slew_system_check must refuse what the numerics cannot take. */
#include <stdint.h>
#include <string.h>

#include "pipeline.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { NFIELDS = 12, NRIG = 9, NEED = NFIELDS * sizeof(double) + 3 };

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
    if (size >= NEED + NRIG * sizeof(double)) {
        double r[NRIG];
        memcpy(r, data + NEED, sizeof r);
        sys.payload_mass = r[0];
        sys.payload_inertia = r[1];
        sys.payload_offset = r[2];
        sys.shaft_stiffness = r[3];
        sys.kelvin_voigt = r[4];
        sys.modal_damping = r[5];
        sys.La = r[6];
        sys.gauge_at = r[7];
        sys.thickness = r[8];
    }
    size_t modes = 1 + tail[0] % 4;
    unsigned kinds = tail[1] & ((1u << SLEW_MODEL_KIND_COUNT) - 1);
    if (!kinds)
        kinds = (1u << SLEW_MODEL_KIND_COUNT) - 1;
    slew_profile_kind profile =
        (slew_profile_kind)(tail[2] % SLEW_PROFILE_KIND_COUNT);
    fuzz_pipeline(&sys, modes, kinds, profile);
    return 0;
}
