// HDF5 load histories (host-only: no Kokkos header).
#include "LoadsFile.hpp"

#include <hdf5.h>

#include <stdexcept>

namespace icedem {

namespace {
constexpr hsize_t kChunk = 1024;
}

LoadsFile::LoadsFile(const std::string &path, const std::vector<LoadColumn> &columns) : path_(path) {
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0)
    throw std::runtime_error("cannot create " + path);
  const hid_t group = H5Gcreate2(file_, "/loads", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto &c : columns) {
    hsize_t dims = 0, maxDims = H5S_UNLIMITED, chunk = kChunk;
    const hid_t space = H5Screate_simple(1, &dims, &maxDims);
    const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(props, 1, &chunk);
    H5Pset_deflate(props, 4);
    const hid_t ds = H5Dcreate2(group, c.name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, props, H5P_DEFAULT);
    const hid_t strType = H5Tcopy(H5T_C_S1);
    H5Tset_size(strType, c.units.size() + 1);
    const hid_t aspace = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(ds, "units", strType, aspace, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attr, strType, c.units.c_str());
    H5Aclose(attr);
    H5Sclose(aspace);
    H5Tclose(strType);
    H5Pclose(props);
    H5Sclose(space);
    datasets_.push_back(ds);
  }
  H5Gclose(group);
  buffer_.assign(columns.size(), {});
}

LoadsFile::~LoadsFile() {
  try {
    flush();
  } catch (const std::runtime_error &) { // reported by the flush that failed first
  }
  for (auto ds : datasets_)
    H5Dclose(ds);
  if (file_ >= 0)
    H5Fclose(file_);
}

void LoadsFile::append(const std::vector<double> &row) {
  for (size_t c = 0; c < buffer_.size() && c < row.size(); ++c)
    buffer_[c].push_back(row[c]);
  if (!buffer_.empty() && buffer_[0].size() >= kChunk)
    flush();
}

void LoadsFile::flush() {
  if (buffer_.empty() || buffer_[0].empty())
    return;
  const hsize_t count = buffer_[0].size(), offset = rows_, total = rows_ + count;
  for (size_t c = 0; c < datasets_.size(); ++c) {
    bool ok = H5Dset_extent(datasets_[c], &total) >= 0;
    const hid_t fileSpace = H5Dget_space(datasets_[c]);
    H5Sselect_hyperslab(fileSpace, H5S_SELECT_SET, &offset, nullptr, &count, nullptr);
    const hid_t memSpace = H5Screate_simple(1, &count, nullptr);
    ok = ok && H5Dwrite(datasets_[c], H5T_NATIVE_DOUBLE, memSpace, fileSpace, H5P_DEFAULT, buffer_[c].data()) >= 0;
    H5Sclose(memSpace);
    H5Sclose(fileSpace);
    buffer_[c].clear();
    if (!ok)
      throw std::runtime_error("cannot write " + path_ + " (disk full, or the file larger than allowed?)");
  }
  rows_ = total;
  if (H5Fflush(file_, H5F_SCOPE_LOCAL) < 0)
    throw std::runtime_error("cannot write " + path_ + " (disk full, or the file larger than allowed?)");
}

void quietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::vector<double> readLoadColumn(const std::string &path, const std::string &name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are reported as exceptions, not printed
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot open " + path + " as HDF5");
  const std::string full = "/loads/" + name;
  if (H5Lexists(file, "/loads", H5P_DEFAULT) <= 0 || H5Lexists(file, full.c_str(), H5P_DEFAULT) <= 0) {
    H5Fclose(file);
    throw std::runtime_error(path + " has no dataset " + full);
  }
  const hid_t ds = H5Dopen2(file, full.c_str(), H5P_DEFAULT);
  const hid_t space = ds < 0 ? -1 : H5Dget_space(ds);
  const hid_t type = ds < 0 ? -1 : H5Dget_type(ds);
  hsize_t n = 0;
  const bool shaped = space >= 0 && H5Sget_simple_extent_ndims(space) == 1 &&
                      H5Sget_simple_extent_dims(space, &n, nullptr) == 1 && n < (hsize_t(1) << 34) && type >= 0 &&
                      (H5Tget_class(type) == H5T_FLOAT || H5Tget_class(type) == H5T_INTEGER);
  std::vector<double> out(shaped ? n : 0);
  const herr_t status = shaped && n > 0 ? H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) : 0;
  if (type >= 0)
    H5Tclose(type);
  if (space >= 0)
    H5Sclose(space);
  if (ds >= 0)
    H5Dclose(ds);
  H5Fclose(file);
  if (!shaped || status < 0)
    throw std::runtime_error(path + ": " + full + " is not a readable 1-D array of numbers");
  return out;
}

std::vector<std::string> loadColumnNames(const std::string &path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot open " + path + " as HDF5");
  std::vector<std::string> names;
  const hid_t group = H5Gopen2(file, "/loads", H5P_DEFAULT);
  if (group >= 0) {
    H5G_info_t info;
    H5Gget_info(group, &info);
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      char buf[256] = {0};
      if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, buf, sizeof buf, H5P_DEFAULT) < 0)
        break;
      buf[sizeof buf - 1] = '\0';
      names.push_back(buf);
    }
    H5Gclose(group);
  }
  H5Fclose(file);
  return names;
}

} // namespace icedem
