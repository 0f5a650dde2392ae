#include "tests/testing/test_context.h"

#include <stdexcept>

#include "server/core/options.h"

namespace hyselam::testing {

TestContext::TestContext() { Open(); }
TestContext::~TestContext() = default;

void TestContext::Open() {
  auto store = storage::OpenSqliteStore(dir_.File("test.db"));
  if (!store.ok()) throw std::runtime_error(std::string(store.status().message()));
  store_ = std::make_unique<FaultyStore>(std::move(*store));
  maps_ = std::make_unique<core::MapRegistry>(store_.get());
  robots_ = std::make_unique<core::RobotRegistry>(store_.get(), maps_.get());
  if (!maps_->LoadAll().ok() || !robots_->LoadAll().ok()) {
    throw std::runtime_error("cannot load the test database");
  }
  context_.config = core::WithDefaults(config::ServerConfig());
  events_ = std::make_unique<core::EventHub>(context_.config.limits().watch_buffer());
  events_->Attach(maps_.get(), robots_.get());
  context_.events = events_.get();
  auto localization =
      core::LocalizationRegistry::Create(store_.get(), context_.config.localization());
  if (!localization.ok()) throw std::runtime_error("bad default localization options");
  localization_ = std::move(*localization);
  dictionary_ = std::make_unique<core::ObjectDictionary>(store_.get());
  context_.dictionary = dictionary_.get();
  context_.maps = maps_.get();
  context_.robots = robots_.get();
  context_.localization = localization_.get();
}

void TestContext::Restart() {
  dictionary_.reset();
  localization_.reset();
  robots_.reset();
  maps_.reset();
  events_.reset();
  store_.reset();
  Open();
}

}  // namespace hyselam::testing
