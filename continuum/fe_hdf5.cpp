// Writing fe.h5 (docs/data-format-fe.md); read back by fe_hdf5_reader.cpp.
#include "continuum/fe_hdf5.hpp"

#include "io/hdf5_file.hpp"
#include "io/run_identity.hpp"

#include <cmath>
#include <stdexcept>

namespace gouge::continuum {
void write_fe_file(const std::string& path, const FeFileContent& c) {
  // A temporary file renamed over fe.h5: a run killed while writing keeps the
  // last complete file. Every number in fe.h5 is a state or a measurement (no
  // NaN marks anything, docs/data-format-fe.md): a file that would hold a NaN or
  // Inf is refused (io::NonFiniteOutputError) and the previous one is kept.
  io::write_hdf5_atomically(
      path, "gouge-fe",
      [&](const io::Hdf5Object& file) {
        file.set_attribute("version", 1.0);
        file.set_attribute("status", c.status);
        file.set_attribute("completed", c.completed ? 1.0 : 0.0);
        file.set_attribute("length", c.length);
        file.set_attribute("height", c.height);
        file.set_attribute("normal_pressure", c.normal_pressure);
        file.set_attribute(io::run_id_attribute, c.run_id);
        file.write_string("parameters", c.parameters);

        const io::Hdf5Object steps = file.create_group("load_steps");
        auto column = [&](const std::string& name, auto get) {
          std::vector<double> v;
          for (const auto& r : c.steps) v.push_back(get(r));
          steps.write(name, v);
        };
        column("step", [](const LoadStepRecord& r) { return double(r.step); });
        column("time", [](const LoadStepRecord& r) { return r.time; });
        column("top_displacement_x", [](const LoadStepRecord& r) { return r.top_displacement; });
        column("top_displacement_y", [](const LoadStepRecord& r) { return r.top_displacement_y; });
        column("force_x", [](const LoadStepRecord& r) { return r.force_x; });
        column("force_y", [](const LoadStepRecord& r) { return r.force_y; });
        column("friction", [](const LoadStepRecord& r) {
          // 0 where it is undefined: no normal force (p0 = 0), or one too small for
          // the quotient to be a double. Non-finite forces stay non-finite (refused).
          const double mu = r.force_y != 0.0 ? -r.force_x / r.force_y : 0.0;
          return std::isfinite(mu) || !std::isfinite(r.force_x) || !std::isfinite(r.force_y) ? mu : 0.0;
        });
        column("newton_iterations", [](const LoadStepRecord& r) { return double(r.newton_iterations); });
        column("cuts", [](const LoadStepRecord& r) { return double(r.cuts); });
        column("band_width", [](const LoadStepRecord& r) { return r.band_width; });

        const io::Hdf5Object profiles = file.create_group("profiles");
        if (!c.profiles.empty()) {
          const auto& first = c.profiles.front();
          profiles.write("y", first.y);
          for (const auto& info : profile_table) {
            // One row per step: [n_steps][n_y].
            std::vector<double> table;
            table.reserve(c.profiles.size() * first.y.size());
            for (const auto& p : c.profiles) {
              if (p[info.id].size() != first.y.size())
                throw std::invalid_argument("fe.h5: profile '" + std::string(info.name) + "' has " +
                                            std::to_string(p[info.id].size()) + " values for " +
                                            std::to_string(first.y.size()) + " levels");
              table.insert(table.end(), p[info.id].begin(), p[info.id].end());
            }
            profiles.write(std::string(info.name), table, first.y.size());
          }
        }
      },
      io::Finite::required);
}

}  // namespace gouge::continuum
