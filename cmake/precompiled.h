// Third-party headers almost every translation unit of dlap parses (CGAL's kernel and
// Surface_mesh, Eigen): compiled once per target group as a precompiled header
// (DLAP_PRECOMPILED_HEADERS): 15 % of a clean build's CPU time (doc/benchmarks.md). Only
// headers that do not change with dlap's own code belong here.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/property_map.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>
