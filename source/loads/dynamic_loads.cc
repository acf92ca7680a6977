#include <clbc/loads/dynamic_loads.h>

#include <deal.II/base/mpi.h>

#include <map>
#include <sstream>

namespace clbc::loads
{
  using namespace dealii;

  namespace
  {
    std::unique_ptr<FunctionParser<3>>
    make_function(const std::string &expression, const unsigned int n)
    {
      auto f = std::make_unique<FunctionParser<3>>(n);
      f->initialize("x,y,z,t",
                    expression,
                    std::map<std::string, double>(),
                    true);
      return f;
    }
  } // namespace

  DynamicLoads::DynamicLoads(
    const LoadParameters     &prm,
    const lattice::DofLayout &layout,
    const std::function<std::vector<global_dof_index>(const Target &,
                                                      unsigned int,
                                                      const std::string &)>
      &dofs_of)
    : layout(layout)
  {
    const auto        &part    = *layout.partitioner();
    const unsigned int n_owned = part.locally_owned_size();
    const MPI_Comm     comm    = layout.communicator();
    owned_position.resize(n_owned);
    owned_component.resize(n_owned);
    const auto &X = layout.reference_positions();
    for (unsigned int i = 0; i < layout.n_nodes(); ++i)
      for (unsigned int c = 0; c < 3; ++c)
        {
          const unsigned int l = layout.node_local_index()[3 * i + c];
          if (l < n_owned)
            {
              owned_position[l] =
                Point<3>(X[3 * i], X[3 * i + 1], X[3 * i + 2]);
              owned_component[l] = c;
            }
        }

    // prescribed DoFs: each held by one item only
    held_mask.assign(n_owned, false);
    std::vector<std::string> held_by(n_owned);
    unsigned int             n_held    = 0;
    auto                     add_items = [&](const std::vector<LoadItem> &items,
                         const bool                   velocity,
                         const std::string           &entry) {
      for (const auto &item : items)
        {
          const unsigned int index = functions.size();
          functions.push_back(make_function(item.expression, 1));
          for (const auto c : item.components)
            for (const auto d : dofs_of(item.target, c, entry))
              {
                if (!part.in_local_range(d))
                  continue;
                const unsigned int l = part.global_to_local(d);
                if (held_mask[l])
                  {
                    std::ostringstream m;
                    m << "entry '" << entry << "' item '" << item.text
                      << "': the degree of freedom " << char('x' + c)
                      << " of the vertex at (" << owned_position[l]
                      << ") is already prescribed by '" << held_by[l]
                      << "'; a degree of freedom takes one condition";
                    throw std::invalid_argument(m.str());
                  }
                held_mask[l] = true;
                held_by[l]   = item.text;
                held.push_back({l, index, velocity, owned_position[l]});
                ++n_held;
              }
        }
    };
    // The duplicate check is rank-local (each DoF has one owner), but its
    // outcome must be everyone's.
    std::string error;
    try
      {
        add_items(prm.prescribed_displacement,
                  false,
                  "Loads/Prescribed displacement");
        add_items(prm.prescribed_velocity, true, "Loads/Prescribed velocity");
      }
    catch (const std::invalid_argument &e)
      {
        error = e.what();
      }
    for (const auto &e : Utilities::MPI::all_gather(comm, error))
      if (!e.empty())
        throw std::invalid_argument(e);
    n_prescribed_global = Utilities::MPI::sum(n_held, comm);

    // tractions: a third of each boundary triangle's area to each vertex
    for (const auto &item : prm.traction)
      {
        const unsigned int index = functions.size();
        functions.push_back(make_function(item.expression, 1));
        DistributedVector area = layout.make_distributed_vector();
        for (const auto &cell : layout.dof_handler().active_cell_iterators())
          if (cell->is_locally_owned())
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary() &&
                  cell->face(f)->boundary_id() == item.target.boundary_id)
                {
                  const double a = cell->face(f)->measure() / 3.;
                  for (const auto v : cell->face(f)->vertex_indices())
                    for (const auto c : item.components)
                      area(cell->face(f)->vertex_dof_index(v, c)) += a;
                }
        area.compress(VectorOperation::add);
        spread_over_layers(area, prm.traction_layers);
        if (!(area.l1_norm() > 0.))
          throw std::invalid_argument(
            "entry 'Loads/Traction' item '" + item.text +
            "': the mesh has no boundary face with id " +
            std::to_string(item.target.boundary_id) +
            " (a traction acts on boundary faces; faces inside the body carry "
            "no boundary id)");
        // each listed component got the area once: the first one's total
        double first = 0.;
        for (unsigned int l = 0; l < n_owned; ++l)
          if (owned_component[l] == item.components.front())
            first += area.local_element(l);
        traction_area.push_back(Utilities::MPI::sum(first, comm));
        for (unsigned int l = 0; l < n_owned; ++l)
          if (area.local_element(l) > 0. && !held_mask[l])
            tractions.push_back(
              {l, index, area.local_element(l), owned_position[l]});
      }
    n_traction_global =
      Utilities::MPI::sum(static_cast<unsigned int>(tractions.size()), comm);
    v0 = make_function(prm.initial_velocity, 3);
  }

  void
  DynamicLoads::spread_over_layers(DistributedVector &a,
                                   const unsigned int n_layers) const
  {
    if (n_layers == 0)
      return;
    // the volume of the cells at each node, per DoF
    const auto       &dofs      = layout.dof_handler();
    DistributedVector volume_at = layout.make_distributed_vector();
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto v : cell->vertex_indices())
          for (unsigned int c = 0; c < 3; ++c)
            volume_at(cell->vertex_dof_index(v, c)) += cell->measure();
    volume_at.compress(VectorOperation::add);
    volume_at.update_ghost_values();
    DistributedVector next = layout.make_distributed_vector();
    for (unsigned int pass = 0; pass < n_layers; ++pass)
      {
        a.update_ghost_values();
        next = 0.;
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const double V = cell->measure();
              for (unsigned int c = 0; c < 3; ++c)
                {
                  // each vertex's share through this cell, V / 4 of its
                  // cells' volume to each of the cell's 4 vertices
                  double share = 0.;
                  for (const auto v : cell->vertex_indices())
                    {
                      const auto d = cell->vertex_dof_index(v, c);
                      share += a(d) * V / (4. * volume_at(d));
                    }
                  if (share != 0.)
                    for (const auto v : cell->vertex_indices())
                      next(cell->vertex_dof_index(v, c)) += share;
                }
            }
        next.compress(VectorOperation::add);
        a.zero_out_ghost_values();
        a = next;
      }
  }

  double
  DynamicLoads::value(const unsigned int item,
                      const Point<3>    &p,
                      const double       t) const
  {
    functions[item]->set_time(t);
    return functions[item]->value(p);
  }

  void
  DynamicLoads::apply_prescribed(const double       t,
                                 const double       dt,
                                 DistributedVector &u,
                                 DistributedVector &v,
                                 const bool         advance) const
  {
    for (const auto &p : held)
      if (p.is_velocity)
        {
          if (advance)
            u.local_element(p.local) +=
              dt * value(p.item, p.position, t - 0.5 * dt);
          v.local_element(p.local) = value(p.item, p.position, t);
        }
      else
        {
          u.local_element(p.local) = value(p.item, p.position, t);
          v.local_element(p.local) = (value(p.item, p.position, t + dt) -
                                      value(p.item, p.position, t - dt)) /
                                     (2. * dt);
        }
  }

  double
  DynamicLoads::prescribed_acceleration(const Prescribed &p,
                                        const double      t,
                                        const double      dt) const
  {
    if (p.is_velocity)
      return (value(p.item, p.position, t + 0.5 * dt) -
              value(p.item, p.position, t - 0.5 * dt)) /
             dt;
    return (value(p.item, p.position, t + dt) -
            2. * value(p.item, p.position, t) +
            value(p.item, p.position, t - dt)) /
           (dt * dt);
  }

  void
  DynamicLoads::initial_velocity(DistributedVector &v) const
  {
    Vector<double> w(3);
    for (unsigned int l = 0; l < owned_position.size(); ++l)
      {
        v0->vector_value(owned_position[l], w);
        v.local_element(l) = w(owned_component[l]);
      }
  }
} // namespace clbc::loads
