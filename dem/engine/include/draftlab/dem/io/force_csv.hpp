#pragma once
// Force history of one wall or mesh as CSV: time_s,Fx_N,Fy_N,Fz_N,Tx_Nm,Ty_Nm,Tz_Nm,contacts.
#include <filesystem>
#include <fstream>

#include "draftlab/dem/system.hpp"

namespace draftlab::dem::io {

class ForceCsv {
 public:
  ForceCsv(const std::filesystem::path& file, int surface, const std::string& comment = "");
  void append(const System& s);

 private:
  std::ofstream out_;
  int surface_;
};

}  // namespace draftlab::dem::io
