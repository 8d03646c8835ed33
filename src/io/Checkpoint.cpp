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
  std::string error; ///< the first entry that could not be read (the visit stops there)
};

/// Reads one dataset into `out`: a 1-D array of reals or integers, or a fixed-length string.
/// Anything else (another rank, a variable-length string, a read that fails) stops the visit
/// with the reason in `error`; no exception crosses the HDF5 library.
herr_t visitDataset(hid_t file, const char *name, const H5O_info_t *info, void *op) {
  if (info->type != H5O_TYPE_DATASET)
    return 0;
  Visit &visit = *static_cast<Visit *>(op);
  CheckpointData &out = *visit.out;
  const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
  if (ds < 0) {
    visit.error = std::string("cannot open dataset ") + name;
    return -1;
  }
  const hid_t space = H5Dget_space(ds);
  const hid_t type = H5Dget_type(ds);
  const int rank = space < 0 ? -1 : H5Sget_simple_extent_ndims(space);
  const H5T_class_t cls = type < 0 ? H5T_NO_CLASS : H5Tget_class(type);
  hsize_t n = 0;
  herr_t status = 0;
  if (cls == H5T_STRING) {
    if (rank != 0 || H5Tis_variable_str(type) != 0) {
      visit.error = std::string("dataset ") + name + " is not a fixed-length string";
    } else {
      std::string text(H5Tget_size(type), '\0');
      status = H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data());
      text.resize(text.find('\0') == std::string::npos ? text.size() : text.find('\0'));
      out.strings[name] = text;
    }
  } else if (rank != 1 || H5Sget_simple_extent_dims(space, &n, nullptr) != 1 || n > (hsize_t(1) << 34)) {
    visit.error = std::string("dataset ") + name + " is not a 1-D array";
  } else if (cls == H5T_FLOAT) {
    auto &v = out.doubles[name];
    v.resize(n);
    if (n)
      status = H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  } else if (cls == H5T_INTEGER && H5Tget_size(type) == 1) {
    auto &v = out.bytes[name];
    v.resize(n);
    if (n)
      status = H5Dread(ds, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  } else if (cls == H5T_INTEGER) {
    auto &v = out.ints[name];
    v.resize(n);
    if (n)
      status = H5Dread(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  } else {
    visit.error = std::string("dataset ") + name + " is of a type no checkpoint holds";
  }
  if (status < 0 && visit.error.empty())
    visit.error = std::string("cannot read dataset ") + name;
  if (type >= 0)
    H5Tclose(type);
  if (space >= 0)
    H5Sclose(space);
  H5Dclose(ds);
  return visit.error.empty() ? 0 : -1;
}
} // namespace

const std::vector<double> &CheckpointData::d(const std::string &name) const { return entry(doubles, name, "real"); }
const std::vector<long long> &CheckpointData::i(const std::string &name) const { return entry(ints, name, "integer"); }
const std::vector<unsigned char> &CheckpointData::b(const std::string &name) const {
  return entry(bytes, name, "byte");
}
const std::string &CheckpointData::s(const std::string &name) const { return entry(strings, name, "text"); }

void writeAll(hid_t file, const CheckpointData &data);

void writeCheckpoint(const std::string &path, const CheckpointData &data) {
  const std::string tmp = path + ".tmp";
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot create " + tmp);
  // Written whole to the temporary file, which replaces the last checkpoint only when every
  // write and the close succeeded: a full disk leaves the last good checkpoint in place.
  try {
    writeAll(file, data);
  } catch (const std::runtime_error &) {
    H5Fclose(file);
    std::remove(tmp.c_str());
    throw;
  }
  if (H5Fclose(file) < 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + tmp + " (disk full?); the last checkpoint is kept");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw std::runtime_error("cannot move " + tmp + " to " + path + ": " + ec.message());
}

void writeAll(hid_t file, const CheckpointData &data) {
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
    const herr_t status = ds < 0 ? -1 : H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str());
    if (ds >= 0)
      H5Dclose(ds);
    H5Sclose(space);
    H5Pclose(lcpl);
    H5Tclose(type);
    if (status < 0)
      throw std::runtime_error("checkpoint: cannot write " + name);
  }
}

CheckpointData readCheckpoint(const std::string &path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are reported as exceptions, not printed
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot open " + path + " as HDF5");
  CheckpointData out;
  Visit v{&out, {}};
  const herr_t status = H5Ovisit(file, H5_INDEX_NAME, H5_ITER_INC, visitDataset, &v);
  H5Fclose(file);
  if (!v.error.empty())
    throw std::runtime_error(v.error);
  if (status < 0)
    throw std::runtime_error("cannot read its contents (a damaged file?)");
  return out;
}

} // namespace icedem
