#include "cramq/source/episode_source.h"

#include <filesystem>

#include "cramq/btcpp/btcpp.h"

namespace cramq::source {

namespace {

std::string extension(const std::string& path) {
  return std::filesystem::path(path).extension().string();
}

// A cramq log: one episode, read by log::Reader.
class CramlogSource : public EpisodeSource {
 public:
  CramlogSource(std::string path, bool decode_thread)
      : path_(std::move(path)), decode_thread_(decode_thread) {}
  std::size_t episodes() const override { return 1; }
  Result<std::unique_ptr<log::Reader>> open(std::size_t /*index*/, log::Reporter* reporter) override {
    return log::Reader::open(path_, reporter, {.decode_thread = decode_thread_});
  }
  std::vector<std::string> notes(std::size_t /*index*/) const override { return {}; }

 private:
  std::string path_;
  bool decode_thread_;
};

}  // namespace

bool is_foreign_database(const std::string& path) {
  const std::string ext = extension(path);
  return ext == ".btdb" || ext == ".db3";
}

bool is_episode_file(const std::string& path) {
  const std::string ext = extension(path);
  return ext == ".cramlog" || ext == ".btlog" || is_foreign_database(path);
}

Result<std::unique_ptr<EpisodeSource>> open_source(const std::string& path, const SourceOptions& options) {
  const std::string ext = extension(path);
  if (ext == ".btlog") return btcpp::open_btlog(path, options.bt_mapping);
  if (is_foreign_database(path)) return btcpp::open_btdb(path, options.bt_mapping);
  return std::unique_ptr<EpisodeSource>(new CramlogSource(path, options.decode_thread));
}

}  // namespace cramq::source
