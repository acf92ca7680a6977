#include <clbc/io/files.h>
#include <clbc/io/hdf5_file.h>
#include <clbc/problems/checkpoint.h>
#include <clbc/utilities/agreed_error.h>
#include <clbc/version.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <regex>
#include <thread>
#include <unistd.h>

namespace clbc::problems
{
  using namespace dealii;

  namespace
  {
    // The layout written below; bump on any change of it. 2: the output
    // series' XDMF records beside the VTU ones (n_output_series, xdmf/<k>).
    // 4: the writer's build (written_by/*). Format 3 is read too: it lacks
    // only that record. The crack statistics (tracker.n_sites on) came
    // within format 4: a checkpoint of a build before them is refused for
    // its crack.csv columns, so the version tells nothing more.
    constexpr std::uint64_t format_version          = 4;
    constexpr std::uint64_t previous_format_version = 3;
    const std::string       format_name             = "clbc checkpoint";

    // 64-bit FNV-1a: fingerprints, not cryptography.
    struct Fnv
    {
      std::uint64_t h = 14695981039346656037ull;
      template <typename T>
      Fnv &
      add(const T &value)
      {
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, &value, sizeof(T));
        for (const unsigned char b : bytes)
          h = (h ^ b) * 1099511628211ull;
        return *this;
      }
      Fnv &
      add(const std::string &s)
      {
        for (const char c : s)
          add(c);
        return *this;
      }
    };

    // the order of the values in a facet row
    constexpr unsigned int facet_width = 28;

    void
    pack(const fracture::Facet &f, double *row)
    {
      const auto &g = f.geometry;
      row[0]        = g.n_points;
      for (unsigned int k = 0; k < 12; ++k)
        row[1 + k] = g.points[k / 3][k % 3];
      row[13] = g.area;
      for (unsigned int k = 0; k < 3; ++k)
        {
          row[14 + k] = g.centroid[k];
          row[17 + k] = g.normal[k];
        }
      row[20] = g.cut_edges;
      row[21] = g.vertices;
      row[22] = f.time_appeared;
      row[23] = f.damage;
      for (unsigned int k = 0; k < 4; ++k)
        row[24 + k] = g.point_edges[k];
    }

    fracture::Facet
    unpack(const double *row, const unsigned int cell)
    {
      fracture::Facet f;
      auto           &g = f.geometry;
      g.n_points        = static_cast<int>(row[0]);
      for (unsigned int k = 0; k < 12; ++k)
        g.points[k / 3][k % 3] = row[1 + k];
      g.area = row[13];
      for (unsigned int k = 0; k < 3; ++k)
        {
          g.centroid[k] = row[14 + k];
          g.normal[k]   = row[17 + k];
        }
      g.cut_edges     = static_cast<std::uint8_t>(row[20]);
      g.vertices      = static_cast<std::uint8_t>(row[21]);
      f.time_appeared = row[22];
      f.damage        = row[23];
      for (unsigned int k = 0; k < 4; ++k)
        g.point_edges[k] = static_cast<std::uint8_t>(row[24 + k]);
      f.cell = cell;
      return f;
    }

    // Sorted keys and, per sorted position, the local index they came from.
    std::pair<std::vector<std::uint64_t>, std::vector<std::size_t>>
    sorted(const std::vector<std::uint64_t> &keys)
    {
      std::vector<std::size_t> order(keys.size());
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return keys[a] < keys[b];
      });
      std::vector<std::uint64_t> s(keys.size());
      for (std::size_t k = 0; k < keys.size(); ++k)
        s[k] = keys[order[k]];
      return {s, order};
    }

    std::string
    join(const std::vector<std::string> &parts, const char separator)
    {
      std::string s;
      for (std::size_t k = 0; k < parts.size(); ++k)
        s += (k ? std::string(1, separator) : std::string()) + parts[k];
      return s;
    }

    std::vector<std::string>
    split(const std::string &s, const char separator)
    {
      std::vector<std::string> parts;
      if (s.empty())
        return parts;
      std::size_t begin = 0;
      for (;;)
        {
          const auto end = s.find(separator, begin);
          parts.push_back(s.substr(begin, end - begin));
          if (end == std::string::npos)
            return parts;
          begin = end + 1;
        }
    }

    // "Section/Entry" -> value of a restart_relevant_parameters() text
    void
    flatten(const nlohmann::json               &tree,
            const std::string                  &prefix,
            std::map<std::string, std::string> &out)
    {
      for (const auto &[name, node] : tree.items())
        if (node.is_object())
          flatten(node, prefix + name + "/", out);
        else
          out[prefix + name] =
            node.is_string() ? node.get<std::string>() : node.dump();
    }

    // Which entries differ, for the message refusing another input.
    std::string
    describe_differences(const std::string &stored, const std::string &current)
    {
      std::map<std::string, std::string> a, b;
      try
        {
          flatten(nlohmann::json::parse(stored), "", a);
          flatten(nlohmann::json::parse(current), "", b);
        }
      catch (const std::exception &)
        {
          return "the stored input is not readable";
        }
      std::vector<std::string> d;
      for (const auto &[k, v] : b)
        if (!a.count(k))
          d.push_back("entry '" + k + "' is not in the checkpoint");
        else if (a[k] != v)
          d.push_back("entry '" + k + "' is '" + a[k] + "' there and '" + v +
                      "' here");
      for (const auto &[k, v] : a)
        if (!b.count(k))
          d.push_back("the checkpoint's entry '" + k + "' is unknown here");
      if (d.size() > 5)
        {
          const std::size_t more = d.size() - 4;
          d.resize(4);
          d.push_back("and " + std::to_string(more) + " more");
        }
      std::string s;
      for (std::size_t k = 0; k < d.size(); ++k)
        s += (k ? "; " : "") + d[k];
      return s.empty() ? std::string("none found") : s;
    }

    std::string
    not_a_checkpoint(const std::string &path, const std::string &why)
    {
      return "checkpoint '" + path + "' " + why +
             " (clbc writes checkpoint_<step>.h5 files with 'Checkpoint/Every "
             "steps', 'Every wall seconds' or on SIGTERM/SIGINT/SIGUSR1)";
    }

    // The header checks every reader makes first; "" if fine.
    std::string
    check_header(io::Hdf5File      &f,
                 const std::string &path,
                 const std::string &parameters)
    {
      if (!f.error().empty())
        return not_a_checkpoint(path, "cannot be read: " + f.error());
      if (f.shape("format").first == 0 ||
          f.read_string("format") != format_name)
        return not_a_checkpoint(
          path,
          "is not a clbc checkpoint (an HDF5 file without the "
          "'format' = '" +
            format_name + "' record)");
      const auto version = f.read_uint64("format_version");
      if (!f.error().empty())
        return not_a_checkpoint(path, "is damaged: " + f.error());
      if (version != format_version && version != previous_format_version)
        return "checkpoint '" + path + "' is of format version " +
               std::to_string(version) + "; this clbc reads versions " +
               std::to_string(previous_format_version) + " and " +
               std::to_string(format_version);
      const std::string stored = f.read_string("input/parameters");
      if (!f.error().empty())
        return not_a_checkpoint(path, "is damaged: " + f.error());
      if (stored != parameters)
        return "checkpoint '" + path +
               "' was written with another input (a restart may change only "
               "'Time/End time', 'Output' entries but 'Probe points', and "
               "'Checkpoint'): " +
               describe_differences(stored, parameters);
      return "";
    }
  } // namespace

  std::string
  checkpoint_file_name(const std::string &directory, const unsigned int step)
  {
    char number[32];
    std::snprintf(number, sizeof(number), "checkpoint_%06u.h5", step);
    return directory + "/" + number;
  }

  DynamicCheckpoint::DynamicCheckpoint(const Simulation          &sim,
                                       const loads::DynamicLoads &loads,
                                       const std::string         &parameters)
    : sim(sim)
    , loads(loads)
    , parameters(parameters)
  {
    const auto        &layout  = *sim.layout;
    const auto        &part    = *layout.partitioner();
    const unsigned int n_owned = part.locally_owned_size();
    const MPI_Comm     comm    = sim.comm;

    // A DoF's vertex: the smallest coarse id x 4 + vertex over the cells
    // around it. The owner of a DoF sees all of them (they touch its own
    // cell: locally owned or ghost), whatever the partition.
    constexpr auto none = std::numeric_limits<std::uint64_t>::max();
    dof_keys.assign(n_owned, none);
    std::vector<std::uint64_t> coarse_of_active(sim.tria.n_active_cells(),
                                                none);
    std::uint64_t              mesh_sum = 0;
    for (const auto &cell : layout.dof_handler().active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        const std::uint64_t coarse = cell->id().get_coarse_cell_id();
        coarse_of_active[cell->active_cell_index()] = coarse;
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int c = 0; c < 3; ++c)
            {
              const auto d = cell->vertex_dof_index(v, c);
              if (part.in_local_range(d))
                {
                  auto &k = dof_keys[part.global_to_local(d)];
                  k       = std::min(k, 3 * (4 * coarse + v) + c);
                }
            }
        if (!cell->is_locally_owned())
          continue;
        // the mesh: a sum over cells (any order) of each cell's hash
        Fnv h;
        h.add(coarse).add(static_cast<std::uint64_t>(cell->material_id()));
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int c = 0; c < 3; ++c)
            h.add(cell->vertex(v)[c]);
        for (const auto f : cell->face_indices())
          h.add(static_cast<std::uint64_t>(cell->face(f)->at_boundary() ?
                                             cell->face(f)->boundary_id() :
                                             none));
        mesh_sum += h.h;
      }
    MPI_Allreduce(&mesh_sum, &mesh_fingerprint, 1, MPI_UINT64_T, MPI_SUM, comm);
    AssertThrow(std::find(dof_keys.begin(), dof_keys.end(), none) ==
                  dof_keys.end(),
                ExcMessage("checkpoint: an owned DoF without a cell"));

    for (const auto a : sim.lattice->cell_active_index())
      cell_keys.push_back(coarse_of_active[a]);

    // external-work DoFs: (DoF, load item); a DoF takes each item once.
    // (DoF key << 16 | item) is unique below 2^48 DoF keys and 2^16 items.
    bool fits =
      dof_keys.empty() || *std::max_element(dof_keys.begin(), dof_keys.end()) <
                            (std::uint64_t(1) << 48);
    for (const auto &p : loads.prescribed())
      {
        work_keys.push_back((dof_keys[p.local] << 16) | p.item);
        fits = fits && p.item < (1u << 16);
      }
    for (const auto &d : loads.traction_dofs())
      {
        work_keys.push_back((dof_keys[d.local] << 16) | d.item);
        fits = fits && d.item < (1u << 16);
      }
    AssertThrow(fits,
                ExcMessage("checkpoint: the mesh or the loads are too large "
                           "for the checkpoint's keys"));

    Fnv l;
    for (const auto *keys : {&dof_keys, &cell_keys, &work_keys})
      {
        l.add(static_cast<std::uint64_t>(keys->size()));
        for (const auto k : *keys)
          l.add(k);
      }
    layout_fingerprint = l.h;
  }

  std::string
  DynamicCheckpoint::write(const CheckpointData &data,
                           const std::string    &directory,
                           const unsigned int    keep) const
  {
    const MPI_Comm     comm = sim.comm;
    const unsigned int step = data.solver.n_steps;
    const std::string  path = checkpoint_file_name(directory, step);
    const std::string  tmp  = path + ".tmp";
    std::string        error;

    // Room for the file first: HDF5 1.10 survives a write that fails for a
    // full disk, but not the clean-up of that file at MPI_Finalize. The raw
    // data (8 bytes a value) plus room for HDF5's own records.
    std::uint64_t values = dof_keys.size() * 4 + work_keys.size() * 3 +
                           cell_keys.size() * 2 +
                           data.tracker.facets.size() * (facet_width + 1) +
                           2 * data.tracker.front_track.size() +
                           3 * data.tracker.initiation_positions.size() + 3;
    for (const auto &c : data.series)
      values += c.rows.size() * c.columns.size();
    for (const auto &records : data.outputs)
      {
        for (const auto &r : records.vtu)
          values += 1 + r.second.size() / 8 + 1;
        for (const auto &grid : records.xdmf)
          values += grid.size() / 8 + 1;
      }
    const std::uint64_t bytes =
      8 * Utilities::MPI::sum(values, comm) + parameters.size() + (1 << 20);
    io::on_root(comm, [&]() {
      const std::string probe = tmp + ".space";
      const int         fd    = ::open(probe.c_str(), O_CREAT | O_WRONLY, 0644);
      const int         e = fd < 0 ? errno : ::posix_fallocate(fd, 0, bytes);
      if (fd >= 0)
        ::close(fd);
      std::error_code ec;
      std::filesystem::remove(probe, ec);
      if (e != 0)
        throw std::runtime_error(
          "writing checkpoint '" + path + "' failed: no room for its " +
          std::to_string(bytes) + " bytes (" + std::strerror(e) +
          "); the earlier checkpoints are kept");
    });

    {
      io::Hdf5File f(tmp, io::Hdf5File::Mode::create, comm);
      f.write("format", format_name);
      f.write("format_version", format_version);
      f.write("program_version",
              std::string(CLBC_VERSION " (" CLBC_GIT_REVISION ")"));
      auto build = utilities::this_build();
      if (const char *hook = std::getenv(test_build_variable); hook && *hook)
        build.build = hook;
      f.write("written_by/version", build.version);
      f.write("written_by/git_revision", build.git_revision);
      f.write("written_by/source_diff", build.source_diff);
      f.write("written_by/build", build.build);
      f.write("input/parameters", parameters);
      f.write("mesh_fingerprint", mesh_fingerprint);
      f.write("n_cells", std::uint64_t(sim.mesh_info.n_cells));
      f.write("n_dofs", std::uint64_t(sim.layout->dof_handler().n_dofs()));
      f.write("n_ranks", std::uint64_t(Utilities::MPI::n_mpi_processes(comm)));
      f.write("step", std::uint64_t(step));
      f.write("time", data.solver.t);

      // the solver
      const auto &s = data.solver;
      f.write("solver.dt", s.dt);
      f.write("solver.t", s.t);
      f.write("solver.n_steps", std::uint64_t(s.n_steps));
      f.write_rows("dofs/key", dof_keys, 1);
      f.write_rows("dofs/u", s.u, 1);
      f.write_rows("dofs/v", s.v, 1);
      f.write_rows("dofs/a", s.a, 1);
      f.write_rows("work/key", work_keys, 1);
      f.write_rows("work/u", s.work_u, 1);
      f.write_rows("work/force", s.work_force, 1);
      // per rank: sums whose order a bit-for-bit restart keeps
      f.write_rows("ranks/layout",
                   std::vector<std::uint64_t>{layout_fingerprint},
                   1);
      f.write_rows("ranks/work_local", std::vector<double>{s.work_local}, 1);
      f.write_rows("ranks/energy_local",
                   std::vector<double>{s.energy_local},
                   1);

      // the crack tracker
      const auto &t = data.tracker;
      f.write_rows("cells/key", cell_keys, 1);
      f.write_rows("cells/first_time", t.first_time, 1);
      // the stability watch's windows (format 4 on): written on every rank
      // alike, armed or not
      const auto &w     = data.watch;
      const bool  armed = Utilities::MPI::max(w.w2.empty() ? 0 : 1, comm) == 1;
      f.write("watch.armed", std::uint64_t(armed));
      if (armed)
        {
          f.write_rows("cells/watch_w2", w.w2, 1);
          f.write_rows("cells/watch_rt0", w.rt0, 6);
          f.write_rows("cells/watch_delta", w.delta, 1);
        }
      std::vector<std::uint64_t> facet_keys;
      std::vector<double>        facets(facet_width * t.facets.size());
      for (std::size_t k = 0; k < t.facets.size(); ++k)
        {
          facet_keys.push_back(cell_keys[t.facets[k].cell]);
          pack(t.facets[k], &facets[facet_width * k]);
        }
      f.write_rows("facets/key", facet_keys, 1);
      f.write_rows("facets/data", facets, facet_width);
      std::vector<double> history;
      for (const auto &o : t.history)
        history.insert(history.end(),
                       {double(o.step), o.time, o.area, o.front_position});
      f.write_table("tracker/history", history, 4);
      f.write_table("tracker/tip", {t.tip[0], t.tip[1], t.tip[2]}, 3);
      f.write_table("tracker/initiation_position",
                    {t.initiation_position[0],
                     t.initiation_position[1],
                     t.initiation_position[2]},
                    3);
      f.write("tracker.area", t.area);
      f.write("tracker.speed", t.speed);
      f.write("tracker.max_speed", t.max_speed);
      f.write("tracker.n_overstretched", std::uint64_t(t.n_overstretched));
      f.write("tracker.initiated", std::uint64_t(t.initiated));
      f.write("tracker.initiation_time", t.initiation_time);
      f.write("tracker.front_speed", t.front_speed);
      f.write("tracker.max_front_speed", t.max_front_speed);
      f.write("front.position", t.front.position);
      f.write("front.n_branches", std::uint64_t(t.front.n_branches));
      f.write("front.max_branches", std::uint64_t(t.front.max_branches));
      f.write("front.first_branch_time", t.front.first_branch_time);
      f.write_table("front/first_branch_position",
                    {t.front.first_branch_position[0],
                     t.front.first_branch_position[1],
                     t.front.first_branch_position[2]},
                    3);
      f.write("front.branch_candidate_time", t.front.branch_candidate_time);
      f.write("front.branch_candidate_front", t.front.branch_candidate_front);
      for (unsigned int d = 0; d < 3; ++d)
        f.write("front.branch_candidate_" + std::string(1, char('x' + d)),
                t.front.branch_candidate_position[d]);
      // the crack statistics
      f.write("tracker.n_sites", std::uint64_t(t.n_sites));
      f.write("tracker.main_area", t.main_area);
      f.write("tracker.smoothed_front_speed", t.smoothed_front_speed);
      f.write("tracker.max_smoothed_front_speed", t.max_smoothed_front_speed);
      f.write("front.cell_size", t.front.cell_size);
      std::vector<double> sites, track;
      for (const auto &p : t.initiation_positions)
        sites.insert(sites.end(), {p[0], p[1], p[2]});
      for (const auto &o : t.front_track)
        track.insert(track.end(), {o[0], o[1]});
      f.write_table("tracker/initiation_positions", sites, 3);
      f.write_table("tracker/front_track", track, 2);

      // the run loop
      const auto &r = data.run;
      for (const auto &[name, value] :
           std::vector<std::pair<const char *, double>>{
             {"run.dt", r.watch.dt},
             {"run.dt_nominal", r.watch.dt_nominal},
             {"run.min_dt", r.watch.min_dt},
             {"run.stable_dt_initial", r.stable_dt_initial},
             {"run.K0", r.K0},
             {"run.U0", r.U0},
             {"run.energy_floor", r.energy_floor},
             {"run.max_relative_residual", r.max_relative_residual},
             {"run.max_work", r.max_work},
             {"run.last_crack_row_area", r.last_crack_row_area},
             {"run.next_output_time", r.next_output_time}})
        f.write(name, value);
      for (const auto &[name, value] :
           std::vector<std::pair<const char *, std::uint64_t>>{
             {"run.n_reductions", r.watch.n_reductions},
             {"run.n_outputs", r.n_outputs},
             {"run.last_output_step", r.last_output_step},
             {"run.last_series_step", r.last_series_step},
             {"run.warned_dt", r.watch.warned_dt},
             {"run.watch_full_checks", r.watch.n_full_checks},
             {"run.watch_trips", r.watch.n_trips},
             {"run.watch_rollbacks", r.watch.n_rollbacks},
             {"run.watch_backstop_finds", r.watch.n_backstop_finds}})
        f.write(name, value);

      // the series so far; the VTU records live on rank 0
      f.write("n_series", std::uint64_t(data.series.size()));
      for (std::size_t k = 0; k < data.series.size(); ++k)
        {
          const auto         &c = data.series[k];
          std::vector<double> rows;
          for (const auto &row : c.rows)
            rows.insert(rows.end(), row.begin(), row.end());
          const std::string g = "series/" + std::to_string(k);
          f.write(g + "/columns", join(c.columns, ','));
          f.write_table(g + "/rows", rows, c.columns.size());
        }
      f.write("n_output_series", std::uint64_t(data.outputs.size()));
      for (std::size_t k = 0; k < data.outputs.size(); ++k)
        {
          const auto &o       = data.outputs[k];
          const auto  records = Utilities::MPI::broadcast(comm, o.vtu, 0);
          std::vector<double>      times;
          std::vector<std::string> files;
          for (const auto &[time, file] : records)
            times.push_back(time), files.push_back(file);
          const std::string g = "vtu/" + std::to_string(k);
          f.write_table(g + "/times", times, 1);
          f.write(g + "/files", join(files, '\n'));
          // the .xdmf's <Grid> elements (XML: no NUL in them)
          const std::string x = "xdmf/" + std::to_string(k);
          f.write(x + "/grids",
                  Utilities::MPI::broadcast(comm, join(o.xdmf, '\0'), 0));
          f.write(x + "/mesh_file",
                  Utilities::MPI::broadcast(comm, o.mesh_file, 0));
        }
      error = f.close();
    }
    // Test hook (tests/checks/check_stop_signals.py): with
    // CLBC_TEST_CHECKPOINT_DELAY_S=s every rank waits s seconds here, with
    // the file written but not yet under its name: a slow write of a large
    // checkpoint, for signals to arrive during it.
    static const double test_delay_s = []() {
      const char *s = std::getenv("CLBC_TEST_CHECKPOINT_DELAY_S");
      return s != nullptr ? std::atof(s) : 0.;
    }();
    if (test_delay_s > 0.)
      std::this_thread::sleep_for(std::chrono::duration<double>(test_delay_s));

    // complete on disk (fsync), then under its name, the name itself on
    // disk (fsync of the directory: a crash right after the rename would
    // otherwise lose the new name on some file systems); else gone
    io::on_root(comm, [&]() {
      if (error.empty())
        {
          const int fd = ::open(tmp.c_str(), O_RDONLY);
          if (fd < 0 || ::fsync(fd) != 0)
            error = std::string("cannot sync it: ") + std::strerror(errno);
          if (fd >= 0)
            ::close(fd);
        }
      std::error_code ec;
      if (error.empty())
        {
          std::filesystem::rename(tmp, path, ec);
          if (ec)
            error = "cannot rename '" + tmp + "': " + ec.message();
        }
      if (error.empty())
        {
          const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY);
          // (EINVAL: a file system that does not sync directories)
          if (fd < 0 || (::fsync(fd) != 0 && errno != EINVAL))
            {
              const std::string why = std::strerror(errno);
              if (fd >= 0)
                ::close(fd);
              throw std::runtime_error(
                "writing checkpoint '" + path +
                "': it is written, but the directory cannot be synced (" + why +
                "): it may not survive a crash of this machine");
            }
          ::close(fd);
        }
      if (!error.empty())
        {
          std::filesystem::remove(tmp, ec);
          throw std::runtime_error("writing checkpoint '" + path +
                                   "' failed (disk full?): " + error +
                                   "; the earlier checkpoints are kept");
        }
    });
    if (!error.empty()) // the other ranks' view of a failure rank 0 noted
      throw Agreed<std::runtime_error>("writing checkpoint '" + path +
                                       "' failed");

    // the newest `keep` of the steps up to this one (files of later steps
    // are an abandoned continuation: overwritten when the run gets there)
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        std::vector<std::pair<unsigned long, std::filesystem::path>> found;
        const std::regex pattern("checkpoint_([0-9]+)\\.h5");
        std::error_code  ec;
        for (const auto &e : std::filesystem::directory_iterator(directory, ec))
          {
            std::smatch       m;
            const std::string name = e.path().filename().string();
            if (std::regex_match(name, m, pattern) && std::stoul(m[1]) <= step)
              found.emplace_back(std::stoul(m[1]), e.path());
          }
        std::sort(found.begin(), found.end());
        for (std::size_t k = 0; k + keep < found.size(); ++k)
          std::filesystem::remove(found[k].second, ec);
      }
    return path;
  }

  CheckpointData
  DynamicCheckpoint::read(const std::string &path, bool &same_partition) const
  {
    const MPI_Comm     comm    = sim.comm;
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    CheckpointData     data;
    data.path = path;
    std::string        refused;
    io::Hdf5File       f(path, io::Hdf5File::Mode::read, comm);
    refused = check_header(f, path, parameters);
    if (refused.empty() &&
        f.read_uint64("mesh_fingerprint") != mesh_fingerprint)
      refused = "checkpoint '" + path + "' is of another mesh (" +
                std::to_string(f.read_uint64("n_cells")) +
                " cells; this one has " +
                std::to_string(sim.mesh_info.n_cells) +
                ", or the same number with other vertices, ids or order)";
    if (refused.empty() && !f.error().empty())
      refused = not_a_checkpoint(path, "is damaged: " + f.error());
    // the ranks decide together: the reads below are independent, but the
    // close is collective
    refused = Utilities::MPI::broadcast(comm, refused, 0);
    if (!refused.empty())
      {
        f.close();
        throw CheckpointError(refused);
      }

    // values by key; back into local order
    auto by_key = [&](const std::vector<std::uint64_t> &keys,
                      const std::string                &key_table,
                      const std::vector<std::string>   &tables,
                      const std::string                &what) {
      const auto [wanted, order] = sorted(keys);
      std::vector<std::vector<double>> found, out(tables.size());
      f.read_rows_by_key(key_table, wanted, tables, found, what);
      for (std::size_t j = 0; j < tables.size(); ++j)
        {
          const std::size_t w =
            keys.empty() ? 1 : found[j].size() / keys.size();
          out[j].resize(found[j].size());
          for (std::size_t k = 0; k < keys.size(); ++k)
            std::copy_n(&found[j][w * k], w, &out[j][w * order[k]]);
        }
      return out;
    };

    auto &s     = data.solver;
    s.dt        = f.read_double("solver.dt");
    s.t         = f.read_double("solver.t");
    s.n_steps   = f.read_uint64("solver.n_steps");
    auto expect = [&](const std::vector<double> &v,
                      const std::size_t          n,
                      const std::string         &what) {
      if (v.size() != n)
        f.fail("'" + what + "' is not of this mesh's size");
    };
    {
      const auto dofs =
        by_key(dof_keys, "dofs/key", {"dofs/u", "dofs/v", "dofs/a"}, "DoFs");
      s.u = dofs[0], s.v = dofs[1], s.a = dofs[2];
      const auto work =
        by_key(work_keys, "work/key", {"work/u", "work/force"}, "loaded DoFs");
      s.work_u = work[0], s.work_force = work[1];
      for (const auto *v : {&s.u, &s.v, &s.a})
        expect(*v, dof_keys.size(), "dofs");
      for (const auto *v : {&s.work_u, &s.work_force})
        expect(*v, work_keys.size(), "work");
    }
    // On the same partition each rank's sums go on as they were; else
    // rank 0 takes the totals.
    int same = 0;
    if (f.read_uint64("n_ranks") == n_ranks)
      {
        const auto layouts = f.read_uint64_table("ranks/layout");
        same = layouts.size() == n_ranks && layouts[rank] == layout_fingerprint;
      }
    same_partition = Utilities::MPI::min(same, comm) == 1;
    {
      const auto work_local   = f.read_table("ranks/work_local", 1);
      const auto energy_local = f.read_table("ranks/energy_local", 1);
      if (work_local.size() != f.shape("ranks/layout").first ||
          energy_local.size() != work_local.size() || work_local.empty())
        f.fail("the per-rank sums are incomplete");
      else if (same_partition)
        s.work_local = work_local[rank], s.energy_local = energy_local[rank];
      else if (rank == 0)
        for (std::size_t r = 0; r < work_local.size(); ++r)
          s.work_local += work_local[r], s.energy_local += energy_local[r];
    }

    auto &t = data.tracker;
    t.first_time =
      by_key(cell_keys, "cells/key", {"cells/first_time"}, "cells")[0];
    expect(t.first_time, cell_keys.size(), "cells/first_time");
    {
      // the facets of this rank's cells, in cell order as observe() has them
      const auto [wanted, order] = sorted(cell_keys);
      std::vector<std::vector<double>> rows;
      std::vector<char>                found;
      f.read_rows_by_key(
        "facets/key", wanted, {"facets/data"}, rows, "facets", &found);
      if (f.error().empty() && rows[0].size() != facet_width * wanted.size())
        f.fail("'facets/data' is not a facet table");
      if (f.error().empty())
        for (std::size_t k = 0; k < wanted.size(); ++k)
          if (found[k])
            t.facets.push_back(unpack(&rows[0][facet_width * k], order[k]));
      std::sort(t.facets.begin(),
                t.facets.end(),
                [](const fracture::Facet &a, const fracture::Facet &b) {
                  return a.cell < b.cell;
                });
    }
    const auto history = f.read_table("tracker/history", 4);
    for (std::size_t k = 0; k + 3 < history.size(); k += 4)
      t.history.push_back({static_cast<unsigned int>(history[k]),
                           history[k + 1],
                           history[k + 2],
                           history[k + 3]});
    const auto tip      = f.read_table("tracker/tip", 3);
    const auto position = f.read_table("tracker/initiation_position", 3);
    if (tip.size() == 3 && position.size() == 3)
      {
        t.tip                 = Point<3>(tip[0], tip[1], tip[2]);
        t.initiation_position = Point<3>(position[0], position[1], position[2]);
      }
    else
      f.fail("the crack tip is missing");
    t.area            = f.read_double("tracker.area");
    t.speed           = f.read_double("tracker.speed");
    t.max_speed       = f.read_double("tracker.max_speed");
    t.n_overstretched = f.read_uint64("tracker.n_overstretched");
    t.initiated       = f.read_uint64("tracker.initiated") != 0;
    t.initiation_time = f.read_double("tracker.initiation_time");
    t.front_speed       = f.read_double("tracker.front_speed");
    t.max_front_speed   = f.read_double("tracker.max_front_speed");
    t.front.position    = f.read_double("front.position");
    t.front.n_branches  = f.read_uint64("front.n_branches");
    t.front.max_branches = f.read_uint64("front.max_branches");
    t.front.first_branch_time = f.read_double("front.first_branch_time");
    const auto branch = f.read_table("front/first_branch_position", 3);
    if (branch.size() == 3)
      t.front.first_branch_position = Point<3>(branch[0], branch[1], branch[2]);
    else
      f.fail("the first branch position is missing");
    // a pending branch (absent from checkpoints of builds before it: none)
    if (f.has_attribute("front.branch_candidate_time"))
      {
        t.front.branch_candidate_time =
          f.read_double("front.branch_candidate_time");
        t.front.branch_candidate_front =
          f.read_double("front.branch_candidate_front");
        for (unsigned int d = 0; d < 3; ++d)
          t.front.branch_candidate_position[d] = f.read_double(
            "front.branch_candidate_" + std::string(1, char('x' + d)));
      }
    // the crack statistics (a checkpoint of a build before them has other
    // crack.csv columns, which the crack observer refuses)
    t.n_sites              = f.read_uint64("tracker.n_sites");
    t.main_area            = f.read_double("tracker.main_area");
    t.smoothed_front_speed = f.read_double("tracker.smoothed_front_speed");
    t.max_smoothed_front_speed =
      f.read_double("tracker.max_smoothed_front_speed");
    t.front.cell_size = f.read_double("front.cell_size");
    const auto sites  = f.read_table("tracker/initiation_positions", 3);
    for (std::size_t k = 0; k + 2 < sites.size(); k += 3)
      t.initiation_positions.emplace_back(sites[k], sites[k + 1], sites[k + 2]);
    const auto track = f.read_table("tracker/front_track", 2);
    for (std::size_t k = 0; k + 1 < track.size(); k += 2)
      t.front_track.push_back({{track[k], track[k + 1]}});

    auto &r                 = data.run;
    r.watch.dt              = f.read_double("run.dt");
    r.watch.dt_nominal      = f.read_double("run.dt_nominal");
    r.watch.min_dt          = f.read_double("run.min_dt");
    r.stable_dt_initial     = f.read_double("run.stable_dt_initial");
    r.K0                    = f.read_double("run.K0");
    r.U0                    = f.read_double("run.U0");
    r.energy_floor          = f.read_double("run.energy_floor");
    r.max_relative_residual = f.read_double("run.max_relative_residual");
    r.max_work              = f.read_double("run.max_work");
    r.last_crack_row_area   = f.read_double("run.last_crack_row_area");
    r.next_output_time      = f.read_double("run.next_output_time");
    r.watch.n_reductions    = f.read_uint64("run.n_reductions");
    r.n_outputs             = f.read_uint64("run.n_outputs");
    r.last_output_step      = f.read_uint64("run.last_output_step");
    r.last_series_step      = f.read_uint64("run.last_series_step");
    r.watch.warned_dt       = f.read_uint64("run.warned_dt") != 0;
    if (f.read_uint64("format_version") != previous_format_version)
      {
        r.watch.n_full_checks    = f.read_uint64("run.watch_full_checks");
        r.watch.n_trips          = f.read_uint64("run.watch_trips");
        r.watch.n_rollbacks      = f.read_uint64("run.watch_rollbacks");
        r.watch.n_backstop_finds = f.read_uint64("run.watch_backstop_finds");
        if (f.read_uint64("watch.armed") != 0)
          {
            auto w = by_key(cell_keys,
                            "cells/key",
                            {"cells/watch_w2", "cells/watch_rt0", "cells/watch_delta"},
                            "cells");
            expect(w[0], cell_keys.size(), "cells/watch_w2");
            expect(w[1], 6 * cell_keys.size(), "cells/watch_rt0");
            expect(w[2], cell_keys.size(), "cells/watch_delta");
            data.watch = {std::move(w[0]), std::move(w[1]), std::move(w[2])};
          }
      }

    const std::uint64_t n_series = f.read_uint64("n_series");
    for (std::uint64_t k = 0; k < n_series && k < 16 && f.error().empty(); ++k)
      {
        const std::string g = "series/" + std::to_string(k);
        SeriesRows        c;
        c.columns               = split(f.read_string(g + "/columns"), ',');
        const auto        rows  = f.read_table(g + "/rows", c.columns.size());
        const std::size_t width = std::max<std::size_t>(c.columns.size(), 1);
        for (std::size_t i = 0; i + width <= rows.size(); i += width)
          c.rows.emplace_back(rows.begin() + i, rows.begin() + i + width);
        data.series.push_back(c);
      }
    const std::uint64_t n_outputs = f.read_uint64("n_output_series");
    for (std::uint64_t k = 0; k < n_outputs && k < 16 && f.error().empty(); ++k)
      {
        const std::string g     = "vtu/" + std::to_string(k);
        const auto        times = f.read_table(g + "/times", 1);
        const auto        files = split(f.read_string(g + "/files"), '\n');
        if (times.size() != files.size())
          f.fail("the VTU records of '" + g + "' are incomplete");
        io::OutputRecords records;
        for (std::size_t i = 0; i < times.size() && i < files.size(); ++i)
          records.vtu.emplace_back(times[i], files[i]);
        const std::string x = "xdmf/" + std::to_string(k);
        records.xdmf        = split(f.read_string(x + "/grids"), '\0');
        records.mesh_file   = f.read_string(x + "/mesh_file");
        data.outputs.push_back(records);
      }
    if (s.n_steps != f.read_uint64("step") || !(s.dt > 0.))
      f.fail("its step and time step do not agree");

    // the writer: of format 3 the version and revision from program_version
    // ("0.1.0 (292ef07)"), the build unknown
    auto      &w = data.written_by;
    const bool recorded =
      f.read_uint64("format_version") != previous_format_version;
    if (!recorded)
      {
        const std::string p = f.read_string("program_version");
        const auto        b = p.find(" (");
        w.version           = p.substr(0, b);
        if (b != std::string::npos && p.back() == ')')
          w.git_revision = p.substr(b + 2, p.size() - b - 3);
      }
    else
      {
        w.version      = f.read_string("written_by/version");
        w.git_revision = f.read_string("written_by/git_revision");
        w.source_diff  = f.read_string("written_by/source_diff");
        w.build        = f.read_string("written_by/build");
      }
    const auto here = utilities::this_build();
    data.same_build = recorded && w == here;

    const std::string e = f.close();
    if (!e.empty())
      throw CheckpointError(
        not_a_checkpoint(path, "is damaged or incomplete: " + e));
    if (!recorded)
      sim.log << "  warning: checkpoint '" << path << "' was written by "
              << w.describe()
              << ", in format 3, which does not record the build: the run "
                 "continues, but cannot be told bit-identical to one "
                 "straight through"
              << std::endl;
    else if (!data.same_build)
      sim.log << "  warning: checkpoint '" << path
              << "' was written by another build, " << w.describe()
              << "; this is " << here.describe()
              << ": the run continues, but is no longer bit-identical to one "
                 "straight through"
              << std::endl;
    return data;
  }

  void
  check_checkpoint_file(const std::string &path,
                        const std::string &parameters,
                        const double       end_time,
                        const MPI_Comm     comm)
  {
    std::string refused;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec))
          refused = "cannot open checkpoint '" + path + "': no such file";
        else if (!std::filesystem::is_regular_file(path, ec))
          refused = "checkpoint '" + path + "' is not a file";
        else if (::access(path.c_str(), R_OK) != 0)
          refused =
            "cannot read checkpoint '" + path + "': " + std::strerror(errno);
        else
          {
            io::Hdf5File f(path, io::Hdf5File::Mode::read, MPI_COMM_SELF);
            refused        = check_header(f, path, parameters);
            const double t = f.read_double("time");
            if (refused.empty() && f.error().empty() &&
                t > end_time * (1. + 1e-12))
              {
                char text[128];
                std::snprintf(text,
                              sizeof(text),
                              "entry 'Time/End time' = %g s is before the "
                              "time of checkpoint '",
                              end_time);
                refused = text + path + "', " + std::to_string(t) +
                          " s: a restart runs on from there";
              }
            f.close();
          }
      }
    refused = Utilities::MPI::broadcast(comm, refused, 0);
    if (!refused.empty())
      throw CheckpointError(refused);
  }
} // namespace clbc::problems
