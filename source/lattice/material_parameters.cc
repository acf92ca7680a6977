#include <clbc/io/parameter_parsing.h>
#include <clbc/lattice/material_parameters.h>
#include <clbc/model/box_lattice_strength.h>
#include <clbc/model/fracture_law.h>
#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/utilities.h>

#include <cmath>
#include <stdexcept>

namespace clbc::lattice
{
  using namespace dealii::Patterns;
  using dealii::ParameterHandler;

  double
  MaterialConstants::shear_wave_speed() const
  {
    return std::sqrt(young_modulus / (2. * (1. + poisson_ratio) * density));
  }

  namespace
  {
    // Physically possible constants; `where` names the entry.
    void
    validate(const MaterialConstants &m,
             const std::string       &type,
             const std::string       &where)
    {
      try
        {
          model::validate_elastic_constants(m.young_modulus, m.poisson_ratio);
          if (type == "nonlinear")
            model::validate(m.shape);
        }
      catch (const std::exception &e)
        {
          throw std::invalid_argument(where + ": " + e.what());
        }
      if (!(m.density > 0.) || !std::isfinite(m.density))
        io::reject(where + "Density",
                   std::to_string(m.density),
                   "must be a finite number > 0 (kg/m^3)");
      if (!(m.crack_strain > 0.) || !std::isfinite(m.crack_strain))
        io::reject(where + "Crack strain",
                   std::to_string(m.crack_strain),
                   "must be a finite number > 0 (eps_t, dimensionless)");
      if (m.fracture_model ==
            MaterialConstants::FractureModel::fracture_energy &&
          type != "nonlinear")
        io::reject(where + "Fracture model",
                   "fracture energy",
                   "needs 'Potential/Type' = nonlinear (the linear potential "
                   "does not fracture)");
    }

    MaterialConstants::FractureModel
    parse_fracture_model(const std::string &text, const std::string &entry)
    {
      const std::string t = dealii::Utilities::trim(text);
      if (t == "paper")
        return MaterialConstants::FractureModel::paper;
      if (t == "fracture energy")
        return MaterialConstants::FractureModel::fracture_energy;
      io::reject(entry, text, "valid: 'paper' or 'fracture energy'");
    }
  } // namespace

  void
  MaterialConstants::derive_fracture_law(
    const std::string                          &where,
    const std::optional<std::array<double, 3>> &box_hex)
  {
    stretch         = {};
    strength_factor = 0.;
    if (fracture_model == FractureModel::paper)
      return;
    if (!(fracture_energy > 0.) || !std::isfinite(fracture_energy))
      io::reject(where + "Fracture energy",
                 std::to_string(fracture_energy),
                 "'Fracture model' = fracture energy needs G_f, a finite "
                 "number > 0 (J/m^2; about 30 to 150 for concrete)");
    if (!(tensile_strength > 0.) || !std::isfinite(tensile_strength))
      io::reject(where + "Tensile strength",
                 std::to_string(tensile_strength),
                 "'Fracture model' = fracture energy needs f_t, a finite "
                 "number > 0 (Pa; about 2e6 to 5e6 for concrete)");
    try
      {
        shape.r0 =
          box_hex ?
            model::box_lattice_cutoff_for_strength(
              shape, young_modulus, poisson_ratio, *box_hex, tensile_strength) :
            model::cutoff_for_strength(shape, young_modulus, tensile_strength);
        // kappa of f_t = kappa E m(r0) at the r0 found (the box's to 1e-10)
        strength_factor =
          tensile_strength / (young_modulus * model::bond_peak_strain(shape));
        crack_strain = model::bond_peak_stretch(shape) - 1.;
        stretch = model::stretch_for_fracture_energy(model::NonlinearSW(shape),
                                                     young_modulus,
                                                     poisson_ratio,
                                                     fracture_energy);
      }
    catch (const std::exception &e)
      {
        throw std::invalid_argument(where + ": " + e.what());
      }
  }

  void
  MaterialParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Material");
    prm.declare_entry(
      "Young modulus",
      "10e9",
      Double(),
      "Young's modulus E of the continuum the lattice reproduces (Pa), > 0.");
    prm.declare_entry(
      "Poisson ratio",
      "0.2",
      Double(),
      "Poisson's ratio nu (dimensionless), -1 < nu < 1/2. The three-body "
      "constant vanishes at nu = 1/4 and is negative above.");
    prm.declare_entry("Density",
                      "2400",
                      Double(),
                      "Mass density (kg/m^3), > 0; gives the lumped mass "
                      "rho V / 4 per particle of each cell.");
    prm.declare_entry(
      "Crack strain",
      "1.3e-4",
      Double(),
      "eps_t, the strain at the peak of the uniaxial stress-strain curve "
      "(dimensionless, > 0): a cell with at least 3 of its 6 bonds stretched "
      "beyond rt = 1 + 10 eps_t is over-stretched and holds a crack facet "
      "(paper Eq. 39). Post-processing only: it never changes the forces. "
      "Not used with 'Fracture model' = fracture energy: there eps_t is the "
      "strain at the bond's force peak of the law f_t gives, and a bond is "
      "over-stretched from the post-peak opening 2 G_f / f_t on (m), the "
      "same on every bond whatever the cell size (doc/theory.md section "
      "10).");
    prm.declare_entry(
      "Fracture model",
      "paper",
      Selection("paper|fracture energy"),
      "'paper': the two-body law of 'Potential/Cut-off' for every cell, so "
      "that the fracture energy per unit crack area grows with the cell size "
      "(the paper's model; its examples' default). 'fracture energy': the "
      "cut-off is chosen so that the uniaxial peak stress is 'Tensile "
      "strength', and beyond its force peak each bond's law is stretched in "
      "proportion to 1 / (its length) so that the energy per unit crack area "
      "is 'Fracture energy' on any mesh (doc/theory.md section 10); "
      "'Potential/Cut-off' and 'Crack strain' are then not used.");
    prm.declare_entry(
      "Fracture energy",
      "0",
      Double(),
      "G_f (J/m^2, > 0), the energy per unit crack area of 'Fracture model' "
      "= fracture energy (unused in paper mode). Concrete: about 30 to 150. "
      "A bond longer than a length the run prints cannot soften fast enough "
      "to take only its share (snap-back) and takes more; a cell whose "
      "bonds take more than 10 % over G_f is too large, and the mesh is "
      "refused, naming the cell and the bond length allowed.");
    prm.declare_entry(
      "Tensile strength",
      "0",
      Double(),
      "f_t (Pa, > 0), the uniaxial peak stress of 'Fracture model' = "
      "fracture energy (unused in paper mode); sets the cut-off r0 through "
      "the lattice's strength factor kappa (f_t = kappa E m(r0)): 1.261, "
      "measured, on a mesh from a file; on the built-in box kappa is its "
      "regular lattice's own, derived from it (about 1.61 for cubes; a bar "
      "of the box pulled along an axis peaks at f_t, along a face diagonal "
      "11.6 % lower: doc/theory.md section 10). With the paper's p, q, "
      "gamma: f_t / E from about 4e-6 (r0 = 1.001) to 0.03 (r0 = 1.25). "
      "Concrete: about 2e6 to 5e6.");
    prm.declare_entry(
      "Per material id",
      "",
      Anything(),
      "Constants of other materials, by the mesh's material id (Gmsh physical "
      "volume tag): a semicolon-separated list of 'id: key = value, key = "
      "value', keys among Young modulus, Poisson ratio, Density, Crack strain, "
      "Fracture model, Fracture energy, Tensile strength "
      "and the Potential entries p, q, Cut-off, gamma; unlisted keys take the "
      "values above. E.g. '2: Young modulus = 31.4e9, Cut-off = 1.0144'. Cells "
      "of an id not listed take the values above; at most one id of the mesh "
      "may be unlisted.");
    prm.leave_subsection();

    prm.enter_subsection("Potential");
    prm.declare_entry(
      "Type",
      "nonlinear",
      Selection("nonlinear|linear"),
      "'nonlinear': the modified Stillinger-Weber potential with cut-off "
      "(paper Eq. 3), which fractures; 'linear': its harmonic version "
      "(Eq. 4), purely elastic. One type for all materials.");
    prm.declare_entry("p",
                      "12",
                      Double(),
                      "Repulsive exponent of the two-body term, p > q.");
    prm.declare_entry("q",
                      "6",
                      Double(),
                      "Attractive exponent of the two-body term, q > 0.");
    prm.declare_entry(
      "Cut-off",
      "1.05",
      Double(),
      "Normalised cut-off r0 (bond length / reference length), > 1: a bond "
      "at or beyond it carries no force, nor do the angles it spans.");
    prm.declare_entry("gamma",
                      "0.8",
                      Double(),
                      "Decay constant of the three-body term, > 0.");
    prm.declare_entry(
      "Reference cosine precision",
      "double",
      Selection("double|single"),
      "The precision in which the force loop stores each cell's 12 reference "
      "cosines (the angle terms' cos theta_0). 'double': the exact path. "
      "'single': a reduced path, each cosine rounded to the nearest float "
      "(relative error at most 2^-24 = 6e-8), which halves the largest "
      "stream of the loop (96 of about 220 bytes per cell and step): on meshes "
      "that do not fit in the cache (about 500,000 cells per rank and up) the "
      "step was 3-7 % faster with memory bandwidth to spare and up to a "
      "quarter faster where it was contended; the lattice is then the exact one with "
      "reference angles moved by that rounding: at rest each cell carries a "
      "residual force, at most about that of a strain of 2^-24 (1.5e-9 "
      "measured), and forces at 1 % strain differ from the exact path's by "
      "3e-7 of the largest (doc/performance.md (s)). Energies of single "
      "cells, stiffness bounds and crack checks keep the double cosines. For "
      "'Problem/Type = dynamic fracture' and 'Type = nonlinear' only.");
    prm.leave_subsection();
  }

  void
  MaterialParameters::parse_parameters(
    ParameterHandler                           &prm,
    const std::optional<std::array<double, 3>> &box_hex)
  {
    MaterialConstants &m = default_material;
    prm.enter_subsection("Potential");
    potential_type = prm.get("Type");
    m.shape.p      = prm.get_double("p");
    m.shape.q      = prm.get_double("q");
    m.shape.r0     = prm.get_double("Cut-off");
    m.shape.gamma  = prm.get_double("gamma");
    single_precision_cosines =
      prm.get("Reference cosine precision") == "single";
    prm.leave_subsection();
    if (single_precision_cosines && potential_type != "nonlinear")
      io::reject("Potential/Reference cosine precision",
                 "single",
                 "the reduced path is the nonlinear potential's angle pass; "
                 "'Potential/Type = " +
                   potential_type + "' reads the double cosines (use double)");
    prm.enter_subsection("Material");
    m.young_modulus        = prm.get_double("Young modulus");
    m.poisson_ratio        = prm.get_double("Poisson ratio");
    m.density              = prm.get_double("Density");
    m.crack_strain         = prm.get_double("Crack strain");
    m.fracture_model       = parse_fracture_model(prm.get("Fracture model"),
                                            "Material/Fracture model");
    m.fracture_energy      = prm.get_double("Fracture energy");
    m.tensile_strength     = prm.get_double("Tensile strength");
    const std::string list = prm.get("Per material id");
    prm.leave_subsection();
    validate(m, potential_type, "Material/");
    MaterialConstants defaults = m; // what 'Per material id' keys override
    m.derive_fracture_law("Material/", box_hex);

    per_id.clear();
    const std::string entry = "Material/Per material id";
    for (const auto &f : io::split_items(
           list, 2, entry, "2: Young modulus = 31.4e9, Cut-off = 1.0144"))
      {
        unsigned int id = 0;
        try
          {
            const int i = std::stoi(f[0]);
            if (i < 0 || i > 255 || std::to_string(i) != f[0])
              throw std::invalid_argument("");
            id = i;
          }
        catch (...)
          {
            io::reject(entry,
                       f[0],
                       "'" + f[0] + "' is not a material id (0 to 255)");
          }
        if (per_id.count(id))
          io::reject(entry, f[0], "material id " + f[0] + " is listed twice");
        MaterialConstants c = defaults;
        for (const auto &kv : dealii::Utilities::split_string_list(f[1], ','))
          {
            const auto        eq  = kv.find('=');
            const std::string key = dealii::Utilities::trim(kv.substr(0, eq));
            if (eq == std::string::npos)
              io::reject(entry, kv, "expected 'key = value'");
            if (key == "Fracture model")
              {
                c.fracture_model =
                  parse_fracture_model(kv.substr(eq + 1), entry);
                continue;
              }
            const double v = io::parse_number(kv.substr(eq + 1), entry, kv);
            if (key == "Fracture energy")
              c.fracture_energy = v;
            else if (key == "Tensile strength")
              c.tensile_strength = v;
            else if (key == "Young modulus")
              c.young_modulus = v;
            else if (key == "Poisson ratio")
              c.poisson_ratio = v;
            else if (key == "Density")
              c.density = v;
            else if (key == "Crack strain")
              c.crack_strain = v;
            else if (key == "p")
              c.shape.p = v;
            else if (key == "q")
              c.shape.q = v;
            else if (key == "Cut-off")
              c.shape.r0 = v;
            else if (key == "gamma")
              c.shape.gamma = v;
            else
              io::reject(entry,
                         kv,
                         "unknown key '" + key +
                           "'; valid: Young modulus, Poisson ratio, Density, "
                           "Crack strain, Fracture model, Fracture energy, "
                           "Tensile strength, p, q, Cut-off, gamma");
          }
        validate(c, potential_type, entry + " (id " + f[0] + ") ");
        c.derive_fracture_law(entry + " (id " + f[0] + ") ", box_hex);
        per_id[id] = c;
      }
  }

  std::vector<MaterialConstants>
  MaterialParameters::resolve(
    const std::vector<unsigned int>      &mesh_ids,
    std::map<unsigned int, unsigned int> &group_of) const
  {
    std::vector<MaterialConstants> groups;
    std::vector<unsigned int>      unlisted;
    group_of.clear();
    for (const unsigned int id : mesh_ids)
      {
        const auto it = per_id.find(id);
        if (it == per_id.end())
          unlisted.push_back(id);
        group_of[id] = groups.size();
        groups.push_back(it == per_id.end() ? default_material : it->second);
      }
    for (const auto &[id, c] : per_id)
      if (group_of.count(id) == 0)
        throw Agreed<std::invalid_argument>(
          "entry 'Material/Per material id' lists material id " +
          std::to_string(id) + ", but no cell of the mesh has it");
    if (unlisted.size() > 1)
      {
        std::string ids;
        for (const auto id : unlisted)
          ids += (ids.empty() ? "" : ", ") + std::to_string(id);
        throw Agreed<std::invalid_argument>(
          "the mesh has cells of material ids " + ids +
          " and none of them is listed in 'Material/Per material id': give "
          "each material its constants there (at most one id may take the "
          "default 'Material/...' values)");
      }
    return groups;
  }
} // namespace clbc::lattice
