#pragma once
// The Boost.DLL handle of one plugin library. Shared by every PluginInfo and instance made from
// it, so the library is unloaded only after the last instance has been destroyed.
#include <string>

#include <boost/dll/shared_library.hpp>

#include "lvo/sdk/abi.h"

namespace lvo::host {

struct LoadedLibrary {
  boost::dll::shared_library handle;
  std::string path;
  const lvo_library_descriptor* descriptor = nullptr;
};

}  // namespace lvo::host
