// The single-ray traversals of trees with spheres (KdTree::has_spheres), compiled apart from the
// triangle-only ones in kd_traverse.cpp (kd_traverse_impl.hpp says why).
#include "kd_traverse_impl.hpp"

namespace kdpack {

KDPACK_SPHERE_TRAVERSALS(template)

} // namespace kdpack
