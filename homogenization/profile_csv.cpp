#include "profile_csv.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "io/hdf5_file.hpp"

namespace gouge::homogenization {

void write_profile_csv(const std::filesystem::path& path, const Profile& profile, const Fields& fields,
                       const FieldSet& selected) {
  std::ostringstream out;
  out << "y";
  for (std::size_t f = 0; f < field_count; ++f)
    if (selected[f]) out << "," << field_table[f].name;
  out << "\n";
  char buffer[40];
  for (int k = 0; k < profile.n; ++k) {
    std::snprintf(buffer, sizeof buffer, "%.10g", profile.y(k));
    out << buffer;
    for (std::size_t f = 0; f < field_count; ++f) {
      if (!selected[f]) continue;
      const double v = fields[f][static_cast<std::size_t>(k)];
      if (std::isnan(v))
        out << ",nan";
      else {
        std::snprintf(buffer, sizeof buffer, ",%.10g", v);
        out << buffer;
      }
    }
    out << "\n";
  }
  io::write_text_atomically(path, out.str());
}

}  // namespace gouge::homogenization
