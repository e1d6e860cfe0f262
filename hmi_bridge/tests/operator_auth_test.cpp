// Operators authenticated at the bridge (hmi_bridge/core/operator_auth.h), without sockets:
// tokens by digest, the credentials a request presents, the operator id a message may claim,
// and which addresses need authentication. Every refusal has its accepted control case.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "hmi_bridge/core/operator_auth.h"

namespace usar::bridge {
namespace {

class AuthenticatorTest : public ::testing::Test {
 protected:
  const std::string alice_token_ = "alice-token-0123456789abcdefghijklmnopqrstu";
  const std::string bob_token_ = "bob-token-0123456789abcdefghijklmnopqrstuvwx";
  Authenticator dut_{{{"alice", token_digest(alice_token_)}, {"bob", token_digest(bob_token_)}}};
};

std::string operator_of(const AuthResult& r) {
  if (const auto* id = std::get_if<OperatorIdentity>(&r)) return id->operator_id;
  return "refused: " + std::get<AuthRefusal>(r).reason;
}

TEST(TokenDigest, IsSha256) {
  // FIPS 180-2 test vector.
  EXPECT_EQ(format_token_digest(token_digest("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(TokenDigest, ParsesWhatItFormats) {
  const TokenDigest d = token_digest("some token");
  ASSERT_TRUE(parse_token_digest(format_token_digest(d)).has_value());
  EXPECT_EQ(*parse_token_digest(format_token_digest(d)), d);
  EXPECT_TRUE(parse_token_digest("BA7816BF8F01CFEA414140DE5DAE2223B00361A396177A9CB410FF61F20015AD").has_value());
}

TEST(TokenDigest, RefusesWhatIsNotOne) {
  EXPECT_FALSE(parse_token_digest("").has_value());
  EXPECT_FALSE(parse_token_digest("ba7816bf").has_value());  // too short
  EXPECT_FALSE(parse_token_digest(std::string(63, 'a') + "g").has_value());
  EXPECT_FALSE(parse_token_digest(std::string(66, 'a')).has_value());
}

TEST(GenerateToken, Base64UrlOf32RandomBytes) {
  std::set<std::string> seen;
  for (int i = 0; i < 20; ++i) {
    const std::string t = generate_token();
    EXPECT_EQ(t.size(), 43u);
    EXPECT_EQ(t.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_"),
              std::string::npos)
        << t;
    seen.insert(t);
  }
  EXPECT_EQ(seen.size(), 20u);
}

TEST_F(AuthenticatorTest, EachTokenIsItsOperator) {
  EXPECT_TRUE(dut_.enabled());
  EXPECT_EQ(operator_of(dut_.authenticate(std::string_view(alice_token_))), "alice");
  EXPECT_EQ(operator_of(dut_.authenticate(std::string_view(bob_token_))), "bob");
}

TEST_F(AuthenticatorTest, NoTokenIsRefusedWithHowToAuthenticate) {
  for (const auto& t : {std::optional<std::string_view>(), std::optional<std::string_view>("")}) {
    const auto r = dut_.authenticate(t);
    ASSERT_TRUE(std::holds_alternative<AuthRefusal>(r));
    EXPECT_NE(std::get<AuthRefusal>(r).reason.find("Authorization: Bearer"), std::string::npos);
  }
}

TEST_F(AuthenticatorTest, WrongTokenIsRefusedWithoutEchoingIt) {
  const std::string wrong = "alice-token-0123456789abcdefghijklmnopqrstv";  // one character off
  const auto r = dut_.authenticate(std::string_view(wrong));
  ASSERT_TRUE(std::holds_alternative<AuthRefusal>(r));
  EXPECT_EQ(std::get<AuthRefusal>(r).reason, "token not accepted");
  EXPECT_EQ(operator_of(dut_.authenticate(std::string_view(alice_token_.substr(0, 20)))), "refused: token not accepted");
  EXPECT_EQ(operator_of(dut_.authenticate(std::string_view(std::string(kMaxTokenBytes + 1, 'a')))),
            "refused: token not accepted");
}

TEST(Authenticator, WithoutOperatorsIsOff) { EXPECT_FALSE(Authenticator().enabled()); }

TEST(Authenticator, RefusesSharedTokensAndBadIds) {
  EXPECT_THROW(Authenticator({{"a", token_digest("x")}, {"b", token_digest("x")}}), std::invalid_argument);
  EXPECT_THROW(Authenticator({{"al ice", token_digest("x")}}), std::invalid_argument);
  EXPECT_NO_THROW(Authenticator({{"a", token_digest("x")}, {"b", token_digest("y")}}));
}

TEST(OperatorId, NamesAreShortAndPlain) {
  EXPECT_FALSE(invalid_operator_id("alice.smith-2_x").has_value());
  EXPECT_TRUE(invalid_operator_id("").has_value());
  EXPECT_TRUE(invalid_operator_id(std::string(65, 'a')).has_value());
  EXPECT_TRUE(invalid_operator_id("a;b").has_value());
}

TEST(CookieValue, FindsTheNamedCookie) {
  EXPECT_EQ(cookie_value("a=1; usar_token=xyz; b=2", kSessionCookie).value_or("-"), "xyz");
  EXPECT_EQ(cookie_value("usar_token=\"q\"", kSessionCookie).value_or("-"), "q");
  EXPECT_FALSE(cookie_value("a=1; xusar_token=xyz", kSessionCookie).has_value());
  EXPECT_FALSE(cookie_value("", kSessionCookie).has_value());
}

TEST_F(AuthenticatorTest, BearerHeaderAuthenticates) {
  const std::string h = "Bearer " + alice_token_;
  EXPECT_EQ(operator_of(authenticate_request(dut_, {h, {}, {}, "127.0.0.1:8765", true})), "alice");
  const std::string lower = "bearer " + bob_token_;
  EXPECT_EQ(operator_of(authenticate_request(dut_, {lower, {}, {}, "h", false})), "bob");
}

TEST_F(AuthenticatorTest, OtherAuthorizationSchemesAreRefused) {
  const std::string basic = "Basic " + alice_token_;
  const auto r = authenticate_request(dut_, {basic, {}, {}, "h", true});
  EXPECT_EQ(operator_of(r), "refused: the Authorization header must be 'Bearer <token>'");
}

TEST_F(AuthenticatorTest, NoCredentialsAreRefused) {
  EXPECT_TRUE(std::holds_alternative<AuthRefusal>(authenticate_request(dut_, {{}, "other=1", {}, "h", false})));
}

TEST_F(AuthenticatorTest, SessionCookieAuthenticatesPagesAndTheConsolesOwnWebSocket) {
  const std::string cookie = "usar_token=" + alice_token_;
  EXPECT_EQ(operator_of(authenticate_request(dut_, {{}, cookie, {}, "127.0.0.1:8080", false})), "alice");
  EXPECT_EQ(operator_of(authenticate_request(dut_, {{}, cookie, "http://127.0.0.1:8080", "127.0.0.1:8080", true})),
            "alice");
}

TEST_F(AuthenticatorTest, SessionCookieOnACrossOriginWebSocketIsRefused) {
  // A page on another port of the same host is "same site": the browser sends the cookie anyway.
  const std::string cookie = "usar_token=" + alice_token_;
  for (std::string_view origin : {"http://127.0.0.1:9999", "http://evil.example", "", "null"}) {
    const auto r = authenticate_request(dut_, {{}, cookie, origin, "127.0.0.1:8080", true});
    ASSERT_TRUE(std::holds_alternative<AuthRefusal>(r)) << origin;
    EXPECT_NE(std::get<AuthRefusal>(r).reason.find("own page"), std::string::npos);
    EXPECT_EQ(std::get<AuthRefusal>(r).reason.find(alice_token_), std::string::npos);
  }
}

TEST(ClaimedOperator, OwnOrEmptyIsAccepted) {
  const OperatorIdentity alice{"alice"};
  EXPECT_FALSE(claimed_operator_refusal(alice, "alice").has_value());
  EXPECT_FALSE(claimed_operator_refusal(alice, "").has_value());
}

TEST(ClaimedOperator, AnotherOperatorsIdIsRefusedWithBothNames) {
  const auto why = claimed_operator_refusal(OperatorIdentity{"alice"}, "bob");
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("'bob'"), std::string::npos);
  EXPECT_NE(why->find("authenticated as 'alice'"), std::string::npos);
}

TEST(Loopback, Addresses) {
  for (const char* h : {"127.0.0.1", "127.1.2.3", "::1", "localhost"}) EXPECT_TRUE(is_loopback_host(h)) << h;
  for (const char* h : {"0.0.0.0", "::", "192.168.1.10", "10.0.0.1", "128.0.0.1", "example.org", ""})
    EXPECT_FALSE(is_loopback_host(h)) << h;
}

TEST(Exposure, NonLoopbackNeedsAuthentication) {
  const auto why = exposure_refusal("hmi.http.host", "0.0.0.0", false);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("hmi.http.host: '0.0.0.0'"), std::string::npos);
  EXPECT_NE(why->find("hmi.auth.tokens_file"), std::string::npos);
  EXPECT_FALSE(exposure_refusal("hmi.http.host", "0.0.0.0", true).has_value());
  EXPECT_FALSE(exposure_refusal("hmi.http.host", "127.0.0.1", false).has_value());
}

}  // namespace
}  // namespace usar::bridge
