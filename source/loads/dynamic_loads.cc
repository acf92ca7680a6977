#include <clbc/loads/dynamic_loads.h>
#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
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

  bool
  depends_on_position(const std::string &expression)
  {
    // muParser's names are runs of [A-Za-z0-9_] (its default name
    // characters; a number's exponent 'e' is one such run too, never x, y,
    // z); deal.II does not expose its parser's list of used variables
    const auto is_name = [](const char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    };
    for (std::size_t i = 0; i < expression.size();)
      {
        if (!is_name(expression[i]))
          {
            ++i;
            continue;
          }
        std::size_t j = i;
        while (j < expression.size() && is_name(expression[j]))
          ++j;
        const std::string name = expression.substr(i, j - i);
        if (name == "x" || name == "y" || name == "z")
          return true;
        i = j;
      }
    return false;
  }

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

    // prescribed DoFs: each held by one item only. The duplicate check is
    // rank-local (each DoF has one owner), so a rank that finds one notes it
    // and goes on through every item: dofs_of() is collective, and a rank
    // that stopped early would leave the others in it. The outcome is
    // agreed after the last item.
    held_mask.assign(n_owned, false);
    std::vector<std::string> held_by(n_owned);
    unsigned int             n_held = 0;
    std::string              error;
    auto                     add_items = [&](const std::vector<LoadItem> &items,
                         const bool                   velocity,
                         const std::string           &entry) {
      for (const auto &item : items)
        {
          const unsigned int index = functions.size();
          functions.push_back(make_function(item.expression, 1));
          function_expression.push_back(item.expression);
          function_entry.push_back(entry);
          function_item.push_back(item.text);
          function_begin.push_back(held.size());
          for (const auto c : item.components)
            for (const auto d : dofs_of(item.target, c, entry))
              {
                if (!part.in_local_range(d))
                  continue;
                const unsigned int l = part.global_to_local(d);
                if (held_mask[l])
                  {
                    if (error.empty())
                      {
                        std::ostringstream m;
                        m << "entry '" << entry << "' item '" << item.text
                          << "': the degree of freedom " << char('x' + c)
                          << " of the vertex at (" << owned_position[l]
                          << ") is already prescribed by '" << held_by[l]
                          << "'; a degree of freedom takes one condition";
                        error = m.str();
                      }
                    continue;
                  }
                held_mask[l] = true;
                held_by[l]   = item.text;
                held.push_back({l, index, velocity, owned_position[l]});
                ++n_held;
              }
          function_end.push_back(held.size());
        }
    };
    add_items(prm.prescribed_displacement,
              false,
              "Loads/Prescribed displacement");
    add_items(prm.prescribed_velocity, true, "Loads/Prescribed velocity");
    n_prescribed_functions = functions.size();
    throw_if_any<std::invalid_argument>(comm, error);
    n_prescribed_global = Utilities::MPI::sum(n_held, comm);

    // tractions: a third of each boundary triangle's area to each vertex
    for (const auto &item : prm.traction)
      {
        const unsigned int index = functions.size();
        functions.push_back(make_function(item.expression, 1));
        function_expression.push_back(item.expression);
        function_entry.push_back("Loads/Traction");
        function_item.push_back(item.text);
        function_begin.push_back(tractions.size());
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
        if (!(area.l1_norm() > 0.)) // (a global norm: every rank alike)
          throw Agreed<std::invalid_argument>(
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
        function_end.push_back(tractions.size());
      }
    for (const auto &e : function_expression)
      function_uniform.push_back(!depends_on_position(e));
    for (const auto &p : held)
      held_local.push_back(p.local);
    for (const auto &d : tractions)
      traction_dof_area.push_back(d.area);
    n_traction_global =
      Utilities::MPI::sum(static_cast<unsigned int>(tractions.size()), comm);
    v0 = make_function(prm.initial_velocity, 3);
    check_finite(prm.end_time, prm.initial_velocity, comm);
  }

  void
  DynamicLoads::check_finite(const double       end_time,
                             const std::string &initial_velocity,
                             const MPI_Comm     comm) const
  {
    // Each load function at its targets' positions on this rank (one point
    // if it names none of x, y, z) and at M + 1 equally spaced times over
    // [0, end time], M = 2^16 / (number of points), at least 16: at most
    // max(2^16, 17 x points) evaluations per item, about as many as 4 steps
    // take. The earliest failure on any rank is the message of all.
    std::vector<std::vector<Point<3>>> points(functions.size());
    for (const auto &p : held)
      points[p.item].push_back(p.position);
    for (const auto &d : tractions)
      points[d.item].push_back(d.position);
    std::string error;
    double      first_time = std::numeric_limits<double>::infinity();
    for (unsigned int item = 0; item < functions.size(); ++item)
      {
        auto &x = points[item];
        if (!depends_on_position(function_expression[item]))
          x.assign(1, Point<3>());
        const auto less = [](const Point<3> &a, const Point<3> &b) {
          return std::lexicographical_compare(a.begin_raw(),
                                              a.end_raw(),
                                              b.begin_raw(),
                                              b.end_raw());
        };
        std::sort(x.begin(), x.end(), less);
        x.erase(std::unique(x.begin(), x.end()), x.end());
        if (x.empty())
          continue;
        const unsigned int M =
          std::max<std::size_t>(16, (std::size_t(1) << 16) / x.size());
        for (unsigned int k = 0; k <= M; ++k)
          {
            const double t = k == M ? end_time : end_time * k / M;
            if (!(t < first_time))
              break;
            functions[item]->set_time(t);
            for (const auto &p : x)
              {
                const double g = functions[item]->value(p);
                if (!std::isfinite(g))
                  {
                    std::ostringstream m;
                    m << "entry '" << function_entry[item] << "' item '"
                      << function_item[item] << "': the expression is "
                      << (std::isnan(g) ? "NaN" : "infinite") << " at t = " << t
                      << " s";
                    if (depends_on_position(function_expression[item]))
                      m << " at (" << p << ") m";
                    m << ", a time the run reaches ('Time/End time' = "
                      << end_time << " s); a load must be finite from t = 0 on";
                    error      = m.str();
                    first_time = t;
                    break;
                  }
              }
          }
      }
    // the initial velocity at t = 0: at every owned vertex (its x DoF; a
    // vertex's DoFs have one owner), or once if it names none of x, y, z
    const bool     everywhere = depends_on_position(initial_velocity);
    Vector<double> w(3);
    for (unsigned int l = 0; l < owned_position.size() && error.empty(); ++l)
      if (owned_component[l] == 0)
        {
          const Point<3> p = everywhere ? owned_position[l] : Point<3>();
          v0->vector_value(p, w);
          for (unsigned int c = 0; c < 3 && error.empty(); ++c)
            if (!std::isfinite(w(c)))
              {
                std::ostringstream m;
                m << "entry 'Loads/Initial velocity' = '" << initial_velocity
                  << "': its " << char('x' + c) << " component is "
                  << (std::isnan(w(c)) ? "NaN" : "infinite") << " at (" << p
                  << ") m; the initial velocity must be finite";
                error      = m.str();
                first_time = 0.;
              }
          if (!everywhere)
            break;
        }
    throw_if_any<std::invalid_argument>(comm, error, first_time);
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
    // A load is given from t = 0 on; the central differences of the first
    // step ask for g(-dt) (a displacement's v(0) and a(0)) and h(-dt/2) (a
    // velocity's a(0)). The quadratic through g(0), g(s), g(2s) at -s
    // stands in for g(-s): then v(0) = (g(dt) - g(-dt)) / 2dt is the
    // one-sided (-3 g(0) + 4 g(dt) - g(2dt)) / 2dt (second order), a(0) the
    // one-sided (g(0) - 2 g(dt) + g(2dt)) / dt^2, a(0) of a velocity item
    // (-3 h(0) + 4 h(dt/2) - h(dt)) / dt, and the first half step still
    // moves a displacement item exactly to g(dt): v(0) + dt/2 a(0) =
    // (g(dt) - g(0)) / dt. Nothing is evaluated before t = 0 (a ramp
    // sqrt(t / T) gave NaN there).
    const auto at = [&](const double time) {
      functions[item]->set_time(time);
      return functions[item]->value(p);
    };
    if (t < 0.)
      return 3. * at(0.) - 3. * at(-t) + at(-2. * t);
    return at(t);
  }

  void
  DynamicLoads::apply_prescribed(const double       t,
                                 const double       dt,
                                 DistributedVector &u,
                                 DistributedVector &v,
                                 const bool         advance) const
  {
    double *const uu = u.begin();
    double *const vv = v.begin();
    for (unsigned int f = 0; f < n_prescribed_functions; ++f)
      {
        const unsigned int begin = function_begin[f], end = function_end[f];
        if (begin == end)
          continue;
        const bool is_velocity = held[begin].is_velocity;
        if (function_uniform[f])
          {
            // the same expression at the same t: the same doubles as at
            // each DoF, for one evaluation
            const Point<3> o;
            if (is_velocity)
              {
                if (advance)
                  {
                    // u + dt h as the per-DoF form compiles, fused where
                    // the target has FMA (GCC contracts it there): the
                    // loop-invariant dt h would otherwise be hoisted and
                    // rounded apart
                    const double h = value(f, o, t - 0.5 * dt);
                    for (unsigned int k = begin; k < end; ++k)
                      {
                        double &ul = uu[held_local[k]];
#ifdef __FP_FAST_FMA
                        ul = std::fma(dt, h, ul);
#else
                        ul += dt * h;
#endif
                      }
                  }
                const double h = value(f, o, t);
                for (unsigned int k = begin; k < end; ++k)
                  vv[held_local[k]] = h;
              }
            else
              {
                const double g = value(f, o, t);
                const double w =
                  (value(f, o, t + dt) - value(f, o, t - dt)) / (2. * dt);
                for (unsigned int k = begin; k < end; ++k)
                  {
                    uu[held_local[k]] = g;
                    vv[held_local[k]] = w;
                  }
              }
            continue;
          }
        for (unsigned int k = begin; k < end; ++k)
          {
            const Point<3>    &p = held[k].position;
            const unsigned int l = held_local[k];
            if (is_velocity)
              {
                if (advance)
                  uu[l] += dt * value(f, p, t - 0.5 * dt);
                vv[l] = value(f, p, t);
              }
            else
              {
                uu[l] = value(f, p, t);
                vv[l] = (value(f, p, t + dt) - value(f, p, t - dt)) / (2. * dt);
              }
          }
      }
  }

  // not inlined into the per-item loops: t +- dt and the sums round as in
  // the per-DoF query
  [[gnu::noinline]] double
  DynamicLoads::acceleration(const unsigned int item,
                             const bool         is_velocity,
                             const Point<3>    &p,
                             const double       t,
                             const double       dt) const
  {
    if (is_velocity)
      return (value(item, p, t + 0.5 * dt) - value(item, p, t - 0.5 * dt)) / dt;
    return (value(item, p, t + dt) - 2. * value(item, p, t) +
            value(item, p, t - dt)) /
           (dt * dt);
  }

  double
  DynamicLoads::prescribed_acceleration(const Prescribed &p,
                                        const double      t,
                                        const double      dt) const
  {
    return acceleration(p.item, p.is_velocity, p.position, t, dt);
  }

  void
  DynamicLoads::prescribed_accelerations(const double t,
                                         const double dt,
                                         double      *a) const
  {
    for (unsigned int f = 0; f < n_prescribed_functions; ++f)
      {
        const unsigned int begin = function_begin[f], end = function_end[f];
        if (begin == end)
          continue;
        const bool is_velocity = held[begin].is_velocity;
        if (function_uniform[f])
          std::fill(a + begin,
                    a + end,
                    acceleration(f, is_velocity, Point<3>(), t, dt));
        else
          for (unsigned int k = begin; k < end; ++k)
            a[k] = acceleration(f, is_velocity, held[k].position, t, dt);
      }
  }

  void
  DynamicLoads::traction_forces(const double t, double *F) const
  {
    for (unsigned int f = n_prescribed_functions; f < functions.size(); ++f)
      {
        const unsigned int begin = function_begin[f], end = function_end[f];
        if (function_uniform[f])
          {
            if (begin == end)
              continue;
            const double s = value(f, Point<3>(), t);
            for (unsigned int k = begin; k < end; ++k)
              F[k] = traction_dof_area[k] * s;
          }
        else
          for (unsigned int k = begin; k < end; ++k)
            F[k] = traction_dof_area[k] * value(f, tractions[k].position, t);
      }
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
