/* Centripetal stiffening of the slewing beam (docs/physics.md §19). */
#include "slew.h"

slew_status slew_model_spin_stiffness(const slew_model *m, double *G)
{
    (void)m;
    (void)G;
    return SLEW_ERR_UNSUPPORTED; /* being written (issue 11) */
}
