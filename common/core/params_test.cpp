#include "core/params.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swap::core {
namespace {

struct Example {
  double timeout_s = 10;
  double budget_s = 5;
  void validate() const {
    ParamCheck()
        .range("timeout_s", timeout_s, {0.1, 3600})
        .above("budget_s", budget_s, 0)
        .rule("budget_s", budget_s < timeout_s, "must be < timeout_s")
        .done();
  }
};

TEST(ParamCheck, TheFirstViolationIsThrownUnderItsKey) {
  EXPECT_NO_THROW(Example{}.validate());
  Example e;
  e.timeout_s = NAN;
  try {
    e.validate();
    FAIL();
  } catch (const ParamError& err) {
    EXPECT_EQ(err.key(), "timeout_s");
    EXPECT_EQ(err.problem(), "must be finite (got nan)");
  }
  e = Example{};
  e.budget_s = 20;
  try {
    e.validate();
    FAIL();
  } catch (const ParamError& err) {
    EXPECT_EQ(err.key(), "budget_s");
    EXPECT_EQ(err.problem(), "must be < timeout_s");
  }
}

TEST(ParamCheck, AConfigErrorNamesTheKeyWithItsPrefix) {
  const auto c = Config::fromString("timeout_s: 10\n", "example.yaml");
  Example e;
  e.timeout_s = 0;
  try {
    validateConfig(c, [&] { e.validate(); }, "gain.");
    FAIL();
  } catch (const ConfigError& err) {
    EXPECT_EQ(err.key(), "gain.timeout_s");
    EXPECT_NE(std::string(err.what()).find("must be in [0.1, 3600] (got 0)"), std::string::npos) << err.what();
  }
}

TEST(Config, ACountIsAWholeNumberThatIsNotNegative) {
  EXPECT_EQ(Config::fromString("n: 7\n").getCount("n"), 7u);
  EXPECT_THROW(Config::fromString("n: -1\n").getCount("n"), ConfigError);
  EXPECT_THROW(Config::fromString("n: 1.5\n").getCount("n"), ConfigError);
}

}  // namespace
}  // namespace swap::core
