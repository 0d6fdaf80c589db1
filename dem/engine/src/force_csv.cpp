#include "draftlab/dem/io/force_csv.hpp"

namespace draftlab::dem::io {

ForceCsv::ForceCsv(const std::filesystem::path& file, int surface, const std::string& comment)
    : out_(file), surface_(surface) {
  if (!out_) throw std::runtime_error("cannot write " + file.string());
  out_.precision(10);
  if (!comment.empty()) out_ << "# " << comment << "\n";
  out_ << "time_s,Fx_N,Fy_N,Fz_N,Tx_Nm,Ty_Nm,Tz_Nm,contacts\n";
}

void ForceCsv::append(const System& s) {
  const SurfaceLoad& l = s.surface_load(surface_);
  out_ << s.time_s() << ',' << l.force.x() << ',' << l.force.y() << ',' << l.force.z() << ',' << l.torque.x() << ','
       << l.torque.y() << ',' << l.torque.z() << ',' << l.contacts << '\n';
  out_.flush();
}

}  // namespace draftlab::dem::io
