#include "sph/core/kernel.h"

namespace caisson::sph {
template class WendlandC2<2>;
template class WendlandC2<3>;
} // namespace caisson::sph
