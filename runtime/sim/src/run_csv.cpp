#include "rmpc/sim/run_csv.h"

#include <cerrno>
#include <cstring>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

namespace rmpc::sim {
std::string run_csv_header(std::size_t object_count) {
  std::string h =
      "t,alpha,beta,gamma,theta,u_alpha,u_beta,u_gamma,u_theta,mode,fallback,solve_ms,iterations,"
      "p4x,p4y,p4z,clearance";
  for (std::size_t i = 0; i < object_count; ++i)
    h += fmt::format(",obj{0}_x,obj{0}_y,obj{0}_h,obj{0}_present", i);
  return h;
}

void write_run_csv(std::FILE* out, const RunResult& r) {
  fmt::print(out, "{}\n", run_csv_header(r.object_count));
  fmt::memory_buffer row;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const Sample& s = r.samples[k];
    row.clear();
    auto it = std::back_inserter(row);
    fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{},{:d},{},{},{},{},{},{}", s.t, s.x[0], s.x[1],
                   s.x[2], s.x[3], s.u[0], s.u[1], s.u[2], s.u[3], control::mode_name(s.mode),
                   s.fallback ? 1 : 0, s.solve_ms, s.iterations, s.p4.x(), s.p4.y(), s.p4.z(),
                   s.clearance);
    for (std::size_t i = 0; i < r.object_count; ++i) {
      const ObjectState& o = r.object(k, i);
      fmt::format_to(it, ",{},{},{},{:d}", o.position.x(), o.position.y(), o.height,
                     o.present ? 1 : 0);
    }
    row.push_back('\n');
    std::fwrite(row.data(), 1, row.size(), out);
  }
}

void write_run_csv(const std::filesystem::path& path, const RunResult& r) {
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f)
    throw std::runtime_error(
        fmt::format("{}: cannot open for writing: {}", path.string(), std::strerror(errno)));
  write_run_csv(f.get(), r);
  const bool failed = std::ferror(f.get()) != 0;
  if (std::fclose(f.release()) != 0 || failed)
    throw std::runtime_error(fmt::format("{}: cannot write the file", path.string()));
}

}  // namespace rmpc::sim
