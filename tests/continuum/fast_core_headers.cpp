// The headers of gouge_continuum_core, none of which may bring deal.II in:
// deal.II's config.h defines DEAL_II_NAMESPACE_OPEN, so a core header that
// includes any deal.II header stops this file from compiling. (That the core
// objects need no deal.II symbol is shown by linking continuum_core_tests,
// which has no deal.II library.)
#include "continuum/band_width.hpp"
#include "continuum/closed_form_shear_layer.hpp"
#include "continuum/constitutive_law.hpp"
#include "continuum/cosserat_elasticity.hpp"
#include "continuum/cosserat_plasticity.hpp"
#include "continuum/fe_hdf5.hpp"
#include "continuum/fe_records.hpp"
#include "continuum/profile_fields.hpp"

#ifdef DEAL_II_NAMESPACE_OPEN
#error "a header of gouge_continuum_core includes deal.II"
#endif
