#include <clbc/fracture/fracture_parameters.h>
#include <clbc/io/parameter_parsing.h>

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
      "Check interval",
      "5",
      Selection("1|3|5|15"),
      "Time steps between crack checks (a divisor of 15, the crack-speed "
      "window).");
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
    tip_direction  = d / d.norm();
    check_interval = std::stoi(prm.get("Check interval"));
    prm.leave_subsection();
  }
} // namespace clbc::fracture
