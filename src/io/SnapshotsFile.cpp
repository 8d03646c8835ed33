// Snapshots in HDF5 with an XDMF index (host-only: no Kokkos header).
#include "SnapshotsFile.hpp"

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace icedem {

namespace {
bool writeArray(hid_t group, const char *name, const std::vector<double> &data, hsize_t rows, hsize_t cols,
                const char *units) {
  hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
  const hid_t ds = H5Dcreate2(group, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0) {
    H5Sclose(space);
    return false;
  }
  const bool ok = rows == 0 || H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) >= 0;
  const hid_t strType = H5Tcopy(H5T_C_S1);
  H5Tset_size(strType, std::string(units).size() + 1);
  const hid_t aspace = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(ds, "units", strType, aspace, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, strType, units);
  H5Aclose(attr);
  H5Sclose(aspace);
  H5Tclose(strType);
  H5Dclose(ds);
  H5Sclose(space);
  return ok;
}
} // namespace

SnapshotsFile::SnapshotsFile(const std::string &h5Path, const std::string &xdmfPath)
    : h5Name_(std::filesystem::path(h5Path).filename().string()), xdmfPath_(xdmfPath) {
  file_ = H5Fcreate(h5Path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0)
    throw std::runtime_error("cannot create " + h5Path);
  H5Gclose(H5Gcreate2(file_, "/snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
}

SnapshotsFile::SnapshotsFile(const std::string &h5Path, const std::string &xdmfPath, double upTo)
    : h5Name_(std::filesystem::path(h5Path).filename().string()), xdmfPath_(xdmfPath) {
  if (!std::filesystem::exists(h5Path)) {
    file_ = H5Fcreate(h5Path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0)
      throw std::runtime_error("cannot create " + h5Path);
    H5Gclose(H5Gcreate2(file_, "/snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    return;
  }
  file_ = H5Fopen(h5Path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file_ < 0)
    throw std::runtime_error("cannot open " + h5Path + " to continue it");
  bool dropping = false;
  for (int k = 0;; ++k) {
    const std::string name = "/snapshots/" + std::to_string(k);
    if (H5Lexists(file_, name.c_str(), H5P_DEFAULT) <= 0)
      break;
    double t = 0.0;
    const hid_t group = H5Gopen2(file_, name.c_str(), H5P_DEFAULT);
    const hid_t attr = H5Aopen(group, "time", H5P_DEFAULT);
    H5Aread(attr, H5T_NATIVE_DOUBLE, &t);
    H5Aclose(attr);
    const hid_t ds = H5Dopen2(group, "radius", H5P_DEFAULT);
    const hid_t space = H5Dget_space(ds);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    H5Sclose(space);
    H5Dclose(ds);
    H5Gclose(group);
    if (dropping || t > upTo) {
      dropping = true;
      H5Ldelete(file_, name.c_str(), H5P_DEFAULT);
      continue;
    }
    times_.push_back(t);
    sizes_.push_back(size_t(n));
  }
  writeIndex();
}

SnapshotsFile::~SnapshotsFile() {
  if (file_ >= 0)
    H5Fclose(file_);
}

void SnapshotsFile::write(const SnapshotData &s) {
  const size_t n = s.radius.size();
  const std::string name = "/snapshots/" + std::to_string(times_.size());
  const hid_t group = H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t aspace = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(group, "time", H5T_NATIVE_DOUBLE, aspace, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, H5T_NATIVE_DOUBLE, &s.time);
  H5Aclose(attr);
  H5Sclose(aspace);
  bool ok = group >= 0;
  ok = ok && writeArray(group, "position", s.position, n, 3, "m");
  ok = ok && writeArray(group, "velocity", s.velocity, n, 3, "m/s");
  ok = ok && writeArray(group, "radius", s.radius, n, 1, "m");
  ok = ok && writeArray(group, "intact_bonds", s.intactBonds, n, 1, "1");
  ok = ok && writeArray(group, "fragment", s.fragment, n, 1, "1");
  if (group >= 0)
    H5Gclose(group);
  if (!ok || H5Fflush(file_, H5F_SCOPE_LOCAL) < 0)
    throw std::runtime_error("cannot write a snapshot to " + h5Name_ + " beside " + xdmfPath_ +
                             " (disk full, or the file larger than allowed?)");
  times_.push_back(s.time);
  sizes_.push_back(n);
  writeIndex();
}

void SnapshotsFile::writeIndex() const {
  std::ofstream x(xdmfPath_);
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"ice\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (size_t k = 0; k < times_.size(); ++k) {
    const size_t n = sizes_[k];
    const std::string base = h5Name_ + ":/snapshots/" + std::to_string(k) + "/";
    auto item = [&](const std::string &dims, const std::string &what) {
      return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + base +
             what + "</DataItem>";
    };
    x << "   <Grid Name=\"snapshot_" << k << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << times_[k] << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">" << item(std::to_string(n) + " 3", "position") << "</Geometry>\n"
      << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"
      << item(std::to_string(n) + " 3", "velocity") << "</Attribute>\n";
    for (const char *a : {"radius", "intact_bonds", "fragment"})
      x << "    <Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Node\">" << item(std::to_string(n), a)
        << "</Attribute>\n";
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
}

} // namespace icedem
