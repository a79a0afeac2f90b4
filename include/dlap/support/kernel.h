/// \file
/// The CGAL kernel and mesh types dlap works with by default.
#ifndef DLAP_KERNEL_H
#define DLAP_KERNEL_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

/// Everything of the dlap package: digitization, digital surfaces, estimators, operators.
namespace dlap {

/// Exact predicates (needed by Side_of_triangle_mesh and mesh repair), double constructions.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
/// Point of the kernel.
using Point_3 = Kernel::Point_3;
/// Vector of the kernel.
using Vector_3 = Kernel::Vector_3;
/// The mesh type of digital surfaces, dual triangulations and loaded meshes.
using Surface_mesh = CGAL::Surface_mesh<Point_3>;

}  // namespace dlap

#endif
