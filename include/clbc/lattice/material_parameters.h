// The "Material" and "Potential" subsections: the constants a cell is
// calibrated from, a default and per mesh material id.
#ifndef clbc_lattice_material_parameters_h
#define clbc_lattice_material_parameters_h

#include <clbc/model/potential.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace clbc::lattice
{
  /// Everything a cell of one material is calibrated and identified from.
  struct MaterialConstants
  {
    double                young_modulus = 10e9; // Pa
    double                poisson_ratio = 0.2;
    double                density       = 2400.;  // kg/m^3
    double                crack_strain  = 1.3e-4; // eps_t
    model::NonlinearShape shape;                  // p, q, cut-off, gamma

    /// 'paper': the cut-off and crack strain as given; 'fracture energy':
    /// both from f_t, and the post-peak stretch from G_f (model/fracture_law)
    enum class FractureModel
    {
      paper,
      fracture_energy
    } fracture_model        = FractureModel::paper;
    double fracture_energy  = 0.; // G_f (J/m^2), fracture energy mode
    double tensile_strength = 0.; // f_t (Pa), fracture energy mode
    /// what the fracture model makes of them (inactive in paper mode)
    model::PostPeakStretch stretch;
    /// kappa in f_t = kappa E m(r0), fracture energy mode: the relaxed
    /// unstructured lattice's (model::relaxed_strength_factor, measured) or
    /// the built-in box's (model::box_lattice_strength_factor, derived)
    double strength_factor = 0.;

    /// The fracture energy mode's cut-off, crack strain and stretch from E,
    /// nu, f_t and G_f, for a mesh from a file or, with `box_hex` (its
    /// hexahedron's edges, m), the built-in box, whose regular lattice has a
    /// strength of its own; throws std::invalid_argument naming `where`'s
    /// entry.
    void
    derive_fracture_law(const std::string                          &where,
                        const std::optional<std::array<double, 3>> &box_hex);

    /// A bond is over-stretched beyond rt = 1 + 10 eps_t (paper Eq. 39; in
    /// fracture energy mode from an opening instead:
    /// Lattice::crack_thresholds).
    double
    overstretch_threshold() const
    {
      return 1. + 10. * crack_strain;
    }
    /// c_s = sqrt(E / (2 (1 + nu) rho)) (m/s)
    double
    shear_wave_speed() const;
    /// c_R = 0.9 c_s, the paper's estimate (m/s)
    double
    rayleigh_wave_speed() const
    {
      return 0.9 * shear_wave_speed();
    }
  };

  struct MaterialParameters
  {
    std::string       potential_type; // "nonlinear" or "linear"
    /// the angle pass's reference cosines in single precision (a reduced
    /// path: model::TetLattice::use_single_precision_cosines)
    bool single_precision_cosines = false;
    MaterialConstants default_material;
    /// constants of cells with these material ids (unlisted keys inherit the
    /// default's)
    std::map<unsigned int, MaterialConstants> per_id;

    /// The materials of a mesh whose distinct material ids are `mesh_ids`:
    /// group index per id (in `group_of`) and the constants per group. Ids
    /// listed in 'Per material id' get theirs; at most one id may be left
    /// unlisted (it takes the default); throws naming the entry otherwise.
    std::vector<MaterialConstants>
    resolve(const std::vector<unsigned int>      &mesh_ids,
            std::map<unsigned int, unsigned int> &group_of) const;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// `box_hex`: the built-in box's hexahedron (m), if the mesh is the
    /// box (derive_fracture_law()).
    void
    parse_parameters(dealii::ParameterHandler                   &prm,
                     const std::optional<std::array<double, 3>> &box_hex);
  };
} // namespace clbc::lattice

#endif
