// The `fracture energy` model (doc/theory.md §10): the paper's two-body law
// with its cut-off r0 chosen from the tensile strength f_t and, beyond the
// bond's force peak, stretched per bond length so that the energy per unit
// crack area is the fracture energy G_f on any mesh. Free of deal.II.
#ifndef clbc_model_fracture_law_h
#define clbc_model_fracture_law_h

#include <clbc/model/potential.h>

namespace clbc::model
{
  /// The relaxed uniaxial peak stress of a tetrahedral lattice over E m(r0),
  /// m = P'(rt_p) / P''(1) the bond's peak force per unit stiffness at rest
  /// (a strain). Measured, not derived: the relaxed stress-strain runs of
  /// doc/validation/stress_strain.md (a 4,994-cell Gmsh cube, nu = 0.2,
  /// p = 12, q = 6, gamma = 0.8) give 3.047 MPa at E = 50 GPa, r0 = 1.0114
  /// (1.262) and 4.866 MPa at r0 = 1.0144 (1.260): the bulk peaks when its
  /// axial bonds reach their own peak (1.30e-4 and 2.05e-4 against rt_p - 1
  /// = 1.298e-4 and 2.069e-4), so the factor does not depend on r0.
  constexpr double relaxed_strength_factor = 1.261;

  /// The energy per unit area of a crack that finds its own path through a
  /// tetrahedral lattice, over that of a plane through an isotropic set of
  /// bonds (for which the law's bonds give exactly G_f). Measured, and a fit:
  /// chosen after the unfitted law gave 0.85 G_f. A plane along a layer of
  /// the built-in box's cells gives 0.851 in closed form
  /// (problems.run_observers), a notched Gmsh bar pulled apart 0.78 to 0.90
  /// over its ligament, mean 0.84, on 4 meshes from 2.5 to 1 mm
  /// (doc/validation/fracture_energy.md). Not yet checked on other crack
  /// paths (bending, branching, shear).
  constexpr double crack_path_factor = 0.85;

  /// rt_p, the stretch of the bond's force peak (P''(rt_p) = 0, 1 < rt_p <
  /// r0), to round-off.
  double
  bond_peak_stretch(const NonlinearShape &shape);

  /// The tail's stretch starts where the paper's bond force has fallen to
  /// this fraction of its peak: the relaxed bulk peaks while its axial bonds
  /// are just past their own peak, so a law stretched (s > 1) from the peak
  /// itself raised the bulk's strength with s (measured on the 4,994-cell
  /// cube at f_t = 3.056 MPa: +9 % at s >= 2, +14 % at s >= 7), while from
  /// 0.8 of the peak force it stays within 2 % of f_t (+1.3 %, +1.6 %; 0.5
  /// gives 0.0 % but halves again the longest bond allowed). Bonds too long
  /// for their share with the tail alone (s2 at its floor) soften faster
  /// from the peak itself (s1 < 1), which does not raise the strength.
  constexpr double stretch_start_force_fraction = 0.8;

  /// Where the post-peak stretch starts: the stretch rt_q > rt_p at which the
  /// paper's bond force has fallen to stretch_start_force_fraction of its
  /// peak.
  double
  stretch_start(const NonlinearShape &shape);

  /// m = P'(rt_p) / P''(1) (dimensionless).
  double
  bond_peak_strain(const NonlinearShape &shape);

  /// The uniaxial peak stress of the paper's law (Pa): relaxed_strength_factor
  /// E m(r0).
  double
  tensile_strength(const NonlinearShape &shape, double young_modulus);

  /// The cut-offs r0 this code accepts for a strength: [r0_min, r0_max].
  constexpr double strength_cutoff_min = 1.001, strength_cutoff_max = 1.25;

  /// The cut-off r0 (p, q, gamma of `shape`) whose strength kappa E m(r0)
  /// is f_t, to 1e-12 relative, kappa = `strength_factor` (the relaxed
  /// unstructured lattice's by default; box_lattice_strength.h has the
  /// built-in box's). Throws std::invalid_argument naming
  /// 'Material/Tensile strength' and the range of f_t / E it can give.
  double
  cutoff_for_strength(NonlinearShape shape,
                      double         young_modulus,
                      double         f_t,
                      double         strength_factor = relaxed_strength_factor);

  /// The post-peak law of `paper_law` (its cut-off set already) whose
  /// bonds take share / l0 = 2 c1 G_f / (phi E' l0) per unit a to break, E'
  /// = 3 E / (1 - 2 nu), phi = crack_path_factor: a fracture energy per unit
  /// crack area G_f / phi for a crack plane of any orientation through an
  /// isotropic lattice of any cell size, G_f for a crack that picks its path
  /// (doc/theory.md §10). rt_p = bond_peak_stretch(), rt_q =
  /// stretch_start().
  PostPeakStretch
  stretch_for_fracture_energy(const NonlinearSW &paper_law,
                              double             young_modulus,
                              double             poisson_ratio,
                              double             fracture_energy);

  /// The smallest post-peak stretch a bond gets, s1 and s2 alike: its law
  /// then softens 10 times faster than the paper's. A bond too long for its
  /// share of G_f at s1 = s2 = s_min keeps s_min and takes more than its
  /// share: a Gmsh mesh of size h has bonds from about 0.5 h to 2.3 h, so a
  /// law exact for every bond would refuse meshes whose cells hold G_f well.
  /// s -> 0 would be a force that drops to zero at once, a jump the explicit
  /// step and the stability watch (divided by s) do not take well.
  constexpr double min_post_peak_stretch = 0.1;

  /// The largest energy excess a cell may have (cell_energy_excess): a
  /// cell with more is too large for its G_f and f_t, and the mesh is
  /// refused. The tolerance on G_f.
  constexpr double max_cell_energy_excess = 0.1;

  /// The longest bond (m) whose law could take its share at all, with no
  /// energy past the peak: share / pre.
  double
  max_bond_length(const PostPeakStretch &stretch);

  /// The longest bond (m) that takes its share with the tail alone
  /// stretched (s1 = 1, s2 = s_min); longer ones soften faster from the
  /// peak (s1 < 1).
  double
  tail_share_bond_length(const PostPeakStretch &stretch);

  /// The longest bond (m) that takes exactly its share of G_f: share / (pre
  /// + s_min (mid + post)), where s1 and s2 are both at the floor s_min.
  double
  full_share_bond_length(const PostPeakStretch &stretch);

  /// How much more energy per unit crack area than G_f / phi the cell with
  /// bonds of 1 / l0 = inv_l0[0..5] takes, as a fraction: a bond longer than
  /// l_f = full_share_bond_length() takes pre + s_min (mid + post) = share
  /// / l_f where its share is share / l, i.e. l / l_f - 1 more, and the
  /// cell's energy per area weighs its bonds' break energy times their
  /// length equally over crack orientations (doc/theory.md §10):
  /// sum_b max(0, l_b / l_f - 1) / 6. Zero for a cell of bonds up to l_f.
  double
  cell_energy_excess(const PostPeakStretch &stretch, const double *inv_l0);

  /// The post-peak opening (m) at which a bond of a 'fracture energy' law
  /// counts as cracked: w_o = 2 G_f / f_t, the critical opening of the
  /// linear cohesive law with the material's G_f and f_t. The same opening
  /// on every bond, so that the crack bookkeeping does not depend on the
  /// cell size (doc/theory.md §10).
  double
  crack_opening(double fracture_energy, double tensile_strength);

  /// The over-stretch threshold, in the stretch rt' that the paper's law
  /// sees (NonlinearSW::reduced), of a bond with 1 / l0 = il: rt' at the
  /// post-peak opening l0 (rt - rt_p) = w_o, or the bond's cut-off r0 if it
  /// breaks first. For a law without a post-peak stretch (paper mode) the
  /// threshold is the paper's 1 + 10 eps_t instead, not this.
  double
  crack_threshold(const NonlinearSW &potential, double il, double w_o);

  /// The energy a bond of 1 / l0 = il takes from rest to its cut-off, per unit
  /// of its two-body constant a: P(cut-off) - P(1) = -P(1) for the paper's law.
  double
  bond_break_energy(const NonlinearSW &potential, double il);

  /// G of the paper's law for bonds of length l (J/m^2): E' l (-P(1)) / (2
  /// c1), what stretch_for_fracture_energy() makes l-independent.
  double
  paper_fracture_energy(const NonlinearShape &shape,
                        double                young_modulus,
                        double                poisson_ratio,
                        double                bond_length);
} // namespace clbc::model

#endif
