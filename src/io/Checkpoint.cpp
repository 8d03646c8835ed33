// HDF5 checkpoint files (host-only: no Kokkos header).
#include "Checkpoint.hpp"

#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace icedem {

namespace {

template <class T> const T &entry(const std::map<std::string, T> &m, const std::string &name, const char *kind) {
  auto it = m.find(name);
  if (it == m.end())
    throw std::runtime_error(std::string("checkpoint has no ") + kind + " entry '" + name + "'");
  return it->second;
}

void writeArray(hid_t file, const std::string &name, hid_t type, const void *data, hsize_t count) {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t space = H5Screate_simple(1, &count, nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (count > 4096) {
    const hsize_t chunk = count < 65536 ? count : 65536;
    H5Pset_chunk(dcpl, 1, &chunk);
    H5Pset_deflate(dcpl, 1);
  }
  const hid_t ds = H5Dcreate2(file, name.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT);
  if (ds < 0)
    throw std::runtime_error("checkpoint: cannot create dataset " + name);
  if (count > 0 && H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw std::runtime_error("checkpoint: cannot write dataset " + name);
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Pclose(lcpl);
}

struct Visit {
  CheckpointData *out;
};

herr_t visitDataset(hid_t file, const char *name, const H5O_info_t *info, void *op) {
  if (info->type != H5O_TYPE_DATASET)
    return 0;
  CheckpointData &out = *static_cast<Visit *>(op)->out;
  const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
  const hid_t space = H5Dget_space(ds);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  const hid_t type = H5Dget_type(ds);
  const H5T_class_t cls = H5Tget_class(type);
  if (cls == H5T_FLOAT) {
    auto &v = out.doubles[name];
    v.resize(n);
    if (n)
      H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  } else if (cls == H5T_INTEGER && H5Tget_size(type) == 1) {
    auto &v = out.bytes[name];
    v.resize(n);
    if (n)
      H5Dread(ds, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  } else if (cls == H5T_INTEGER) {
    auto &v = out.ints[name];
    v.resize(n);
    if (n)
      H5Dread(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  } else if (cls == H5T_STRING) {
    std::string s(H5Tget_size(type), '\0');
    H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data());
    s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
    out.strings[name] = s;
  }
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(ds);
  return 0;
}

} // namespace

const std::vector<double> &CheckpointData::d(const std::string &name) const { return entry(doubles, name, "real"); }
const std::vector<long long> &CheckpointData::i(const std::string &name) const { return entry(ints, name, "integer"); }
const std::vector<unsigned char> &CheckpointData::b(const std::string &name) const {
  return entry(bytes, name, "byte");
}
const std::string &CheckpointData::s(const std::string &name) const { return entry(strings, name, "text"); }

void writeCheckpoint(const std::string &path, const CheckpointData &data) {
  const std::string tmp = path + ".tmp";
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot create " + tmp);
  for (const auto &[name, v] : data.doubles)
    writeArray(file, name, H5T_NATIVE_DOUBLE, v.data(), v.size());
  for (const auto &[name, v] : data.ints)
    writeArray(file, name, H5T_NATIVE_LLONG, v.data(), v.size());
  for (const auto &[name, v] : data.bytes)
    writeArray(file, name, H5T_NATIVE_UCHAR, v.data(), v.size());
  for (const auto &[name, text] : data.strings) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, text.size() + 1);
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t ds = H5Dcreate2(file, name.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str());
    H5Dclose(ds);
    H5Sclose(space);
    H5Pclose(lcpl);
    H5Tclose(type);
  }
  H5Fclose(file);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw std::runtime_error("cannot move " + tmp + " to " + path + ": " + ec.message());
}

CheckpointData readCheckpoint(const std::string &path) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot open " + path + " as HDF5");
  CheckpointData out;
  Visit v{&out};
  H5Ovisit(file, H5_INDEX_NAME, H5_ITER_INC, visitDataset, &v);
  H5Fclose(file);
  return out;
}

} // namespace icedem
