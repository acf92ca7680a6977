#include <clbc/fracture/fracture_parameters.h>
#include <clbc/io/parameter_parsing.h>

#include <cmath>
#include <string>

namespace clbc::fracture
{
  using namespace dealii::Patterns;
  using dealii::ParameterHandler;

  void
  FractureParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Fracture");
    prm.declare_entry(
      "Thickness",
      "1",
      Double(),
      "Specimen thickness (m), > 0: the apparent crack speed is the crack-area "
      "growth rate over 15 time steps divided by it.");
    prm.declare_entry("Notch tip",
                      "0, 0, 0",
                      Anything(),
                      "Where the crack is expected to start, x, y, z (m): the "
                      "reference point of the crack tip.");
    prm.declare_entry(
      "Tip direction",
      "0, 1, 0",
      Anything(),
      "The crack tip is the crack facet centroid farthest from the notch tip "
      "along this direction (x, y, z, any length > 0).");
    prm.declare_entry(
      "Thickness direction",
      "0, 0, 1",
      Anything(),
      "The direction through the specimen's thickness (x, y, z, any length "
      "> 0, not along the Tip direction; its part along the Tip direction is "
      "dropped). Branches are measured across the crack path in the plane "
      "normal to it, so that a column of cells through the thickness is not "
      "a branch.");
    prm.declare_entry(
      "Check interval",
      "5",
      Selection("1|3|5|15"),
      "Time steps between crack checks (a divisor of 15, the crack-speed "
      "window).");
    prm.declare_entry(
      "Branch section width",
      "0",
      Double(0.),
      "Width (m) of the band, normal to the tip direction, that cuts the "
      "crack surface to count its branches (crack.csv n_branches); 0: 3 h, "
      "with h the edge of a regular tetrahedron of the mean volume of the "
      "main crack's cells (the connected crack surface at the Notch tip, "
      "else the largest), at each check.");
    prm.declare_entry(
      "Branch section lag",
      "0",
      Double(0.),
      "How far (m) behind the crack front position the band is centred; 0: "
      "6 h. A branch is counted once its crack has run this far past the "
      "branch point. The first branch (summary first_branch_time, "
      "first_branch_position) is the first section with two branches or "
      "more that stays so at every check while the front runs on by one "
      "section width: two pieces that join again while the front stands "
      "are a crack with a bridge, not two arms.");
    prm.declare_entry(
      "Minimum branch width",
      "0",
      Double(0.),
      "A connected piece of the crack surface in the band counts as a "
      "branch when it is at least this long (m) in the specimen plane (the "
      "diagonal of its extent along the Tip direction and across the path; "
      "the thickness coordinate does not count): a crack crossing the band "
      "spans its width, over-stretched cells of the process zone, even a "
      "column of them through the thickness, span about a cell. 0: 2 h.");
    prm.declare_entry(
      "Roughness window",
      "0",
      Double(0.),
      "Length (m) along the tip direction of the windows of roughness.csv: "
      "in each, the RMS deviation of the facet centroids from a "
      "least-squares line of the crack path; 0: 5 h.");
    prm.leave_subsection();
  }

  void
  FractureParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Fracture");
    thickness = prm.get_double("Thickness");
    if (!(thickness > 0.) || !std::isfinite(thickness))
      io::reject("Fracture/Thickness", prm.get("Thickness"), "must be > 0 (m)");
    notch_tip = io::parse_point(prm.get("Notch tip"), "Fracture/Notch tip");
    const auto d =
      io::parse_point(prm.get("Tip direction"), "Fracture/Tip direction");
    if (!(d.norm() > 0.))
      io::reject("Fracture/Tip direction",
                 prm.get("Tip direction"),
                 "must be a nonzero vector");
    tip_direction = d / d.norm();
    const dealii::Tensor<1, 3> n =
      io::parse_point(prm.get("Thickness direction"),
                      "Fracture/Thickness direction");
    if (!(n.norm() > 0.))
      io::reject("Fracture/Thickness direction",
                 prm.get("Thickness direction"),
                 "must be a nonzero vector");
    const dealii::Tensor<1, 3> in_plane =
      n / n.norm() - (n / n.norm() * tip_direction) * tip_direction;
    if (!(in_plane.norm() > 1e-6))
      io::reject("Fracture/Thickness direction",
                 prm.get("Thickness direction"),
                 "must not be along the Tip direction");
    thickness_direction  = in_plane / in_plane.norm();
    check_interval       = std::stoi(prm.get("Check interval"));
    branch_section_width = prm.get_double("Branch section width");
    branch_section_lag   = prm.get_double("Branch section lag");
    min_branch_width     = prm.get_double("Minimum branch width");
    roughness_window     = prm.get_double("Roughness window");
    for (const char *entry : {"Branch section width",
                              "Branch section lag",
                              "Minimum branch width",
                              "Roughness window"})
      if (!std::isfinite(prm.get_double(entry)))
        io::reject(std::string("Fracture/") + entry,
                   prm.get(entry),
                   "must be a finite length >= 0 (m), or 0 for the default");
    prm.leave_subsection();
  }
} // namespace clbc::fracture
