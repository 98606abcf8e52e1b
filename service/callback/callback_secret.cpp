#include "service/callback/callback_secret.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

namespace jp::service {

Result<std::string> LoadOrCreateCallbackSecret(const std::string& path, Env& env) {
  // O_EXCL: two replicas starting at once on one volume agree on whichever file won.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd >= 0) {
    const std::string text = RandomHex(env, 32) + "\n";
    const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    const bool synced = ::fsync(fd) == 0;
    ::close(fd);
    if (!written || !synced) {
      ::unlink(path.c_str());
      return Status::InvalidArgument("cannot write the callback secret file " + path);
    }
  } else if (errno != EEXIST) {
    return Status::InvalidArgument("cannot create the callback secret file " + path + ": " +
                                   std::strerror(errno));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument("cannot read the callback secret file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  std::string secret = text.str();
  const char* space = " \t\r\n";
  const std::size_t first = secret.find_first_not_of(space);
  secret = first == std::string::npos
               ? std::string()
               : secret.substr(first, secret.find_last_not_of(space) - first + 1);
  if (secret.size() < kMinCallbackSecretBytes) {
    return Status::InvalidArgument("the callback secret in " + path + " is shorter than " +
                                   std::to_string(kMinCallbackSecretBytes) + " bytes");
  }
  return secret;
}

}  // namespace jp::service
