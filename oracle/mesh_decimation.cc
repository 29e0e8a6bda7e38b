// SPDX-License-Identifier: Apache-2.0
// CGAL lives in this translation unit only (it is slow to compile).
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_ratio_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <array>
#include <vector>

#include "oracle/mesh_preparation.h"

namespace nbv::oracle {

geometry::TriangleMesh DecimateMesh(const geometry::TriangleMesh& mesh, double keep_ratio) {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Point = Kernel::Point_3;
  using SurfaceMesh = CGAL::Surface_mesh<Point>;
  namespace PMP = CGAL::Polygon_mesh_processing;
  namespace SMS = CGAL::Surface_mesh_simplification;

  std::vector<Point> points;
  points.reserve(mesh.num_vertices());
  for (const Eigen::Vector3f& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(mesh.num_faces());
  for (const geometry::TriangleMesh::Face& f : mesh.faces) polygons.push_back({f[0], f[1], f[2]});
  PMP::repair_polygon_soup(points, polygons);
  PMP::orient_polygon_soup(points, polygons);
  SurfaceMesh surface;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, surface);

  using Policies = SMS::GarlandHeckbert_plane_policies<SurfaceMesh, Kernel>;
  Policies policies(surface);
  const SMS::Bounded_normal_change_placement<Policies::Get_placement> placement(
      policies.get_placement());
  SMS::edge_collapse(surface,
                     SMS::Count_ratio_stop_predicate<SurfaceMesh>(keep_ratio),
                     CGAL::parameters::get_cost(policies.get_cost()).get_placement(placement));
  surface.collect_garbage();

  geometry::TriangleMesh out;
  out.vertices.reserve(surface.number_of_vertices());
  for (const auto vertex : surface.vertices()) {
    const Point& p = surface.point(vertex);
    out.vertices.emplace_back(
        static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  for (const auto face : surface.faces()) {
    geometry::TriangleMesh::Face triangle{};
    int k = 0;
    for (const auto vertex : CGAL::vertices_around_face(surface.halfedge(face), surface)) {
      if (k < 3) triangle[k] = static_cast<uint32_t>(vertex.idx());
      ++k;
    }
    if (k == 3 && !geometry::IsDegenerate(out, triangle)) out.faces.push_back(triangle);
  }
  return out;
}

}  // namespace nbv::oracle
