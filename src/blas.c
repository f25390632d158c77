/* OpenBLAS on one thread unless the user asks for more.
 *
 * slew's matrices are small (a few hundred states at most) and its batch
 * work (sweeps) is parallel over points, so BLAS threads only add
 * synchronisation on a loaded or small machine. OpenBLAS reads its thread
 * count from the environment when it is loaded, before this library's
 * constructor runs, so the constructor only lowers the count when the user
 * set none of the variables OpenBLAS reads: OPENBLAS_NUM_THREADS=N (or
 * GOTO_NUM_THREADS, OMP_NUM_THREADS) still gives N threads, and a program
 * that calls openblas_set_num_threads itself overrides this default.
 *
 * A static link pulls this object in through the linker option
 * --undefined=slew_blas_threads_default_ that slew_static and slew.pc
 * carry (CMakeLists.txt). */
#include <stdlib.h>

#include <cblas.h>

void slew_blas_threads_default_(void) __attribute__((constructor));

void slew_blas_threads_default_(void)
{
    if (!getenv("OPENBLAS_NUM_THREADS") && !getenv("GOTO_NUM_THREADS") &&
        !getenv("OMP_NUM_THREADS"))
        openblas_set_num_threads(1);
}
