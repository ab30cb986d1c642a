// ParsePnpMethodList (estimator/pose/pnp.h): `eval ablation --pnp LIST`.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "estimator/pose/pnp.h"

namespace yardstick {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParsePnpMethodList(text);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for '" << text << "'";
  return "";
}

TEST(PnpMethodListTest, ParsesTheListInOrder) {
  EXPECT_EQ(ParsePnpMethodList("epnp,ippe"), (std::vector<PnpMethod>{PnpMethod::kEpnp, PnpMethod::kIppe}));
  EXPECT_EQ(ParsePnpMethodList("ippe,epnp"), (std::vector<PnpMethod>{PnpMethod::kIppe, PnpMethod::kEpnp}));
  EXPECT_EQ(ParsePnpMethodList("sqpnp"), std::vector<PnpMethod>{PnpMethod::kSqpnp});
  EXPECT_EQ(ParsePnpMethodList("ippe_square,iterative"),
            (std::vector<PnpMethod>{PnpMethod::kIppeSquare, PnpMethod::kIterative}));
}

// Empty items are skipped, as the CLI's list parser did before it moved here.
TEST(PnpMethodListTest, EmptyItemsAreSkipped) {
  EXPECT_EQ(ParsePnpMethodList("ippe,"), std::vector<PnpMethod>{PnpMethod::kIppe});
  EXPECT_EQ(ParsePnpMethodList(",epnp,,ippe"), (std::vector<PnpMethod>{PnpMethod::kEpnp, PnpMethod::kIppe}));
}

TEST(PnpMethodListTest, AnEmptyListIsAnInputError) {
  for (const std::string text : {"", ",", ",,"}) {
    const std::string message = ErrorOf(text);
    EXPECT_NE(message.find("--pnp"), std::string::npos) << message;
    EXPECT_NE(message.find("comma-separated"), std::string::npos) << message;
  }
}

TEST(PnpMethodListTest, AnUnknownSolverIsAnInputErrorNamingIt) {
  for (const std::string text : {"p3p", "epnp,p3p", "EPNP", "epnp ,ippe"}) {
    const std::string message = ErrorOf(text);
    EXPECT_NE(message.find("--pnp"), std::string::npos) << message;
    EXPECT_NE(message.find("epnp, ippe, ippe_square, sqpnp, iterative"), std::string::npos) << message;
  }
  EXPECT_NE(ErrorOf("epnp,p3p").find("'p3p'"), std::string::npos);
}

}  // namespace
}  // namespace yardstick
