// Configuration files: TOML text into config::parse_config. A configuration that loads must survive
// being written back (to_toml is what --print-config and a recording's copy of the settings use).
#include "fuzz_targets.hpp"
#include "ugvwatch/config/load.hpp"
#include "ugvwatch/config/to_toml.hpp"

namespace ugvwatch::fuzz {

void fuzz_config(Input input) {
  const std::string_view text(reinterpret_cast<const char*>(input.data()), input.size());
  const auto parsed = config::parse_config(text, "fuzz.toml");
  if (!parsed) {
    require(!parsed.errors().empty(), "a refused configuration has at least one error");
    for (const auto& error : parsed.errors())
      require(!error.where.empty() && !error.message.empty(), "every error says where and what");
    return;
  }
  const std::string written = config::to_toml(parsed.value());
  const auto reread = config::parse_config(written, "to_toml");
  if (!reread) broken("to_toml wrote a configuration that does not load: " + reread.error_text());
  require(reread.value() == parsed.value(), "to_toml, loaded again, gives an equal Config");
  require(config::to_toml(reread.value()) == written, "to_toml of the reloaded Config is the same text");
}

}  // namespace ugvwatch::fuzz
