// Who may read what: the bearer token's rules, without a server.
#include <gtest/gtest.h>

#include "hopnav/core/error.hpp"
#include "http/access.hpp"
#include "http/http_options.hpp"

using hopnav::api::Access;
using hopnav::api::check_access;

namespace {
const std::string kToken = "s3cret-token-0123456789";
}

TEST(Access, WithoutATokenEverythingIsOpen) {
  EXPECT_EQ(check_access({"/api/v1/status", "", ""}, ""), Access::open);
  EXPECT_EQ(check_access({"/", "Bearer whatever", ""}, ""), Access::open);
}

TEST(Access, OnlyTheProbesAreOpenWithAToken) {
  EXPECT_EQ(check_access({"/livez", "", ""}, kToken), Access::open);
  EXPECT_EQ(check_access({"/readyz", "", ""}, kToken), Access::open);
  for (const char* path : {"/healthz", "/", "/api/v1/status", "/api/v1/events", "/tiles/14/1/2.png", "/metrics",
                           "/livez/", "/readyz?x=1", "/LIVEZ"}) {
    EXPECT_EQ(check_access({path, "", ""}, kToken), Access::missing_token) << path;
  }
}

TEST(Access, BearerHeaderOrCookieWithTheRightTokenOnly) {
  EXPECT_EQ(check_access({"/metrics", "Bearer " + kToken, ""}, kToken), Access::allowed);
  EXPECT_EQ(check_access({"/metrics", "bearer  " + kToken + " ", ""}, kToken), Access::allowed);
  EXPECT_EQ(check_access({"/metrics", "", "theme=dark; hopnav_token=" + kToken}, kToken), Access::allowed);
  EXPECT_EQ(check_access({"/metrics", "Bearer " + kToken + "x", ""}, kToken), Access::wrong_token);
  EXPECT_EQ(check_access({"/metrics", "Bearer " + kToken.substr(1), ""}, kToken), Access::wrong_token);
  EXPECT_EQ(check_access({"/metrics", "Basic " + kToken, ""}, kToken), Access::missing_token);
  EXPECT_EQ(check_access({"/metrics", "Bearer", ""}, kToken), Access::missing_token);
  EXPECT_EQ(check_access({"/metrics", "", "hopnav_token_x=" + kToken}, kToken), Access::missing_token);
  EXPECT_EQ(check_access({"/metrics", "", "hopnav_token=nope"}, kToken), Access::wrong_token);
  // A right cookie does not excuse a wrong header: the header is what was sent on purpose.
  EXPECT_EQ(check_access({"/metrics", "Bearer wrong", "hopnav_token=" + kToken}, kToken), Access::wrong_token);
}

TEST(Access, CookieHeadersAreReadByName) {
  EXPECT_EQ(hopnav::api::cookie_value("a=1; b=2;c = 3 ", "c"), "3");
  EXPECT_EQ(hopnav::api::cookie_value("a=1", "b"), "");
  EXPECT_EQ(hopnav::api::cookie_value(";;=;a", "a"), "");
  EXPECT_EQ(hopnav::api::cookie_value("", "a"), "");
}

TEST(Access, SecretsCompareWhole) {
  EXPECT_TRUE(hopnav::api::same_secret(kToken, kToken));
  EXPECT_FALSE(hopnav::api::same_secret("", ""));  // an empty token never matches
  EXPECT_FALSE(hopnav::api::same_secret(kToken + kToken, kToken));
  EXPECT_FALSE(hopnav::api::same_secret("s3cret-token-0123456788", kToken));
}

TEST(Access, WeakOrOddTokensAreRefusedAtStart) {
  EXPECT_NO_THROW(hopnav::HttpOptions::check_token("t", kToken));
  EXPECT_NO_THROW(hopnav::HttpOptions::check_token("t", ""));
  EXPECT_THROW(hopnav::HttpOptions::check_token("t", "short"), hopnav::Error);
  EXPECT_THROW(hopnav::HttpOptions::check_token("t", "has spaces in it, sixteen+"), hopnav::Error);
  EXPECT_THROW(hopnav::HttpOptions::check_token("t", "semi;colon-0123456789"), hopnav::Error);
  EXPECT_THROW(hopnav::HttpOptions::check_token("t", std::string(300, 'a')), hopnav::Error);
}
