# What the slew libraries link, found the same way by the build
# (CMakeLists.txt) and by an installed package (slewConfig.cmake, whose
# static targets name these imported targets):
#   PkgConfig::SLEW_CORE_DEPS  libslew:    LAPACKE, OpenBLAS, GSL (pkg-config)
#   slew_deps::slicot          libslew:    SLICOT (MB05OD; no pkg-config file)
#   OpenMP::OpenMP_C           libslew:    the sweep's threads
#   PkgConfig::SLEW_IO_DEPS    libslew_io: inih, matio, jansson (pkg-config)
# The module lists also fill Requires.private of slew.pc and slew_io.pc.
# libm is linked by name.

# The BLAS and LAPACK are OpenBLAS's, named directly (pkg-config openblas)
# rather than through Debian's libblas.so.3/liblapack.so.3 alternatives,
# which may select the reference BLAS (several times slower at 400 modes).
# libopenblas.so.0 is then a direct dependency, found before the
# liblapack.so.3 that liblapacke (and libslicot) name, so that their LAPACK
# and BLAS calls bind to OpenBLAS whatever the alternatives select.
# GSL: the random number generators and distributions of Monte Carlo
# sweeps (src/analysis/sweep.c).
set(SLEW_CORE_PKG_MODULES lapacke openblas gsl)
set(SLEW_IO_PKG_MODULES inih matio jansson)

find_package(PkgConfig QUIET)

# Defines the imported targets above; sets <found_var> to TRUE, or to FALSE
# and <missing_var> to what could not be found.
function(slew_find_dependencies found_var missing_var)
  set(missing "")
  if(NOT PKG_CONFIG_FOUND)
    list(APPEND missing pkg-config)
  else()
    foreach(component CORE IO)
      if(NOT TARGET PkgConfig::SLEW_${component}_DEPS)
        pkg_check_modules(SLEW_${component}_DEPS QUIET IMPORTED_TARGET
                          ${SLEW_${component}_PKG_MODULES})
        if(NOT SLEW_${component}_DEPS_FOUND)
          list(APPEND missing ${SLEW_${component}_PKG_MODULES})
        endif()
      endif()
    endforeach()
  endif()
  if(NOT TARGET OpenMP::OpenMP_C)
    find_package(OpenMP QUIET COMPONENTS C)
    if(NOT OpenMP_C_FOUND)
      list(APPEND missing OpenMP)
    endif()
  endif()
  if(NOT TARGET slew_deps::slicot)
    find_library(SLEW_SLICOT_LIBRARY slicot)
    if(SLEW_SLICOT_LIBRARY)
      add_library(slew_deps::slicot UNKNOWN IMPORTED)
      set_target_properties(slew_deps::slicot PROPERTIES
                            IMPORTED_LOCATION "${SLEW_SLICOT_LIBRARY}")
    else()
      list(APPEND missing slicot)
    endif()
  endif()
  # SUNDIALS (CVODE and its serial vectors): the nonlinear simulation
  # (src/nlsim.c). Debian's libsundials-dev ships CMake files that want
  # every SUNDIALS component; the two libraries are named directly.
  foreach(lib sundials_cvode sundials_nvecserial)
    if(NOT TARGET slew_deps::${lib})
      find_library(SLEW_${lib}_LIBRARY ${lib})
      if(SLEW_${lib}_LIBRARY)
        add_library(slew_deps::${lib} UNKNOWN IMPORTED)
        set_target_properties(slew_deps::${lib} PROPERTIES
                              IMPORTED_LOCATION "${SLEW_${lib}_LIBRARY}")
      else()
        list(APPEND missing ${lib})
      endif()
    endif()
  endforeach()
  if(missing)
    set(${found_var} FALSE PARENT_SCOPE)
  else()
    set(${found_var} TRUE PARENT_SCOPE)
  endif()
  set(${missing_var} "${missing}" PARENT_SCOPE)
endfunction()
