// VTK XML ImageData writer (cell data, raw appended binary).
#include <cstdint>
#include <cstdio>
#include <vector>

#include "cfd/output.h"

namespace fishrl::cfd {

bool write_vti(const Flow& flow, const std::string& path) {
  const Layout& L = flow.layout();
  const int nx = L.nx, ny = L.ny;
  const std::size_t n = std::size_t(nx) * ny;
  std::vector<float> vel(3 * n), p(n), w(n), m(n);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = std::size_t(j) * nx + i;
      const Vec2 v = flow.velocity_cell(i, j);
      vel[3 * c] = float(v.x), vel[3 * c + 1] = float(v.y), vel[3 * c + 2] = 0.f;
      p[c] = float(flow.pressure_cell(i, j));
      w[c] = float(flow.vorticity_cell(i, j));
      m[c] = float(flow.mu0_cell(i, j));
    }
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const Vec2 o = flow.params().origin;
  const double h = flow.h();
  const std::uint64_t b3 = 3 * n * sizeof(float), b1 = n * sizeof(float);
  std::fprintf(
      f,
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <ImageData WholeExtent=\"0 %d 0 %d 0 1\" Origin=\"%.9g %.9g 0\" Spacing=\"%.9g %.9g %.9g\">\n"
      "    <Piece Extent=\"0 %d 0 %d 0 1\">\n"
      "      <CellData Scalars=\"pressure\" Vectors=\"velocity\">\n"
      "        <DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"appended\" "
      "offset=\"0\"/>\n"
      "        <DataArray type=\"Float32\" Name=\"pressure\" format=\"appended\" offset=\"%llu\"/>\n"
      "        <DataArray type=\"Float32\" Name=\"vorticity\" format=\"appended\" offset=\"%llu\"/>\n"
      "        <DataArray type=\"Float32\" Name=\"mu0\" format=\"appended\" offset=\"%llu\"/>\n"
      "      </CellData>\n"
      "    </Piece>\n"
      "  </ImageData>\n"
      "  <AppendedData encoding=\"raw\">\n_",
      nx, ny, o.x, o.y, h, h, h, nx, ny, (unsigned long long)(8 + b3), (unsigned long long)(16 + b3 + b1),
      (unsigned long long)(24 + b3 + 2 * b1));
  auto block = [&](const std::vector<float>& a) {
    const std::uint64_t nb = a.size() * sizeof(float);
    std::fwrite(&nb, sizeof nb, 1, f);
    std::fwrite(a.data(), sizeof(float), a.size(), f);
  };
  block(vel), block(p), block(w), block(m);
  std::fprintf(f, "\n  </AppendedData>\n</VTKFile>\n");
  return std::fclose(f) == 0;
}

}  // namespace fishrl::cfd
