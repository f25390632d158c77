/* Shared between the models and what is built on their coordinates (the
 * centripetal stiffening of src/spin.c): not part of the public API. */
#ifndef SLEW_MODELS_INTERNAL_H
#define SLEW_MODELS_INTERNAL_H

#include "slew.h"

/* The basis model `kind` is built on: which eigenproblem (*bc, with the
 * payload at the tip), how many of its modes to compute and how many
 * leading ones to skip. */
void slew_model_basis_(slew_model_kind kind, const slew_derived *d,
                       size_t modes, slew_bc *bc, size_t *ncompute,
                       size_t *skip);

#endif
