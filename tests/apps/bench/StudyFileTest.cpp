// The study file's ratios: parsed against the study's scene names and configuration labels (p_bias
// lists expanded), written back by emitStudy(), and every mistake an error naming its key.
#include "bench/StudyFile.h"

#include "gbt/io/Scene.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace
{
using gbt::cli::bench::Study;

const std::string kStudy = "name: r\n"
                           "scenes:\n  - a.yaml\n  - {file: b.yaml, name: narrow}\n"
                           "configs:\n  - {label: RRBT, planner: rrbt}\n"
                           "  - {label: SST, planner: sst, p_bias: [0.0, 0.2]}\n";

Study parse(const std::string &ratios)
{
    return gbt::cli::bench::parseStudy(kStudy + ratios, "study.yaml", "/studies");
}
} // namespace

TEST(StudyFileTest, RatiosNameScenesAndExpandedLabels)
{
    const Study study = parse("ratios:\n  - {scene: narrow, baseline: RRBT, config: SST p_bias 0.2}\n"
                              "  - {baseline: SST p_bias 0, config: RRBT}\n");
    ASSERT_EQ(study.ratios.size(), 2u);
    EXPECT_EQ(study.ratios[0].scene, "narrow");
    EXPECT_EQ(study.ratios[0].baseline, "RRBT");
    EXPECT_EQ(study.ratios[0].config, "SST p_bias 0.2");
    EXPECT_EQ(study.ratios[1].scene, "");
    EXPECT_EQ(study.ratios[1].baseline, "SST p_bias 0");

    // study.yaml keeps them: parsed back, the study emits the same text.
    const std::string emitted = gbt::cli::bench::emitStudy(study);
    const Study back = gbt::cli::bench::parseStudy(emitted, "study.yaml", "/");
    ASSERT_EQ(back.ratios.size(), 2u);
    EXPECT_EQ(back.ratios[0].scene, "narrow");
    EXPECT_EQ(back.ratios[1].scene, "");
    EXPECT_EQ(back.ratios[1].config, "RRBT");
    EXPECT_EQ(gbt::cli::bench::emitStudy(back), emitted);
    EXPECT_TRUE(parse("").ratios.empty());
}

TEST(StudyFileTest, BadRatiosAreErrorsNamingTheKey)
{
    const std::map<std::string, std::string> cases{
        {"ratios: {baseline: RRBT, config: SST p_bias 0}\n", "ratios"},
        {"ratios: [RRBT]\n", "ratios[0]"},
        {"ratios:\n  - {baseline: RRBT, config: SST p_bias 0, colour: red}\n", "ratios[0].colour"},
        {"ratios:\n  - {scene: a, baseline: RRBT, config: SST p_bias 0}\n"
         "  - {scene: wide, baseline: RRBT, config: SST p_bias 0}\n",
         "ratios[1].scene"},
        {"ratios:\n  - {baseline: rrbt, config: SST p_bias 0}\n", "ratios[0].baseline"},
        {"ratios:\n  - {baseline: RRBT, config: SST}\n", "ratios[0].config"},
        {"ratios:\n  - {baseline: RRBT}\n", "ratios[0].config"},
        {"ratios:\n  - {baseline: RRBT, config: RRBT}\n", "ratios[0].config"},
        {"ratios:\n  - {baseline: [RRBT], config: SST p_bias 0}\n", "ratios[0].baseline"},
    };
    for (const auto &[ratios, key] : cases)
    {
        SCOPED_TRACE(ratios);
        try
        {
            parse(ratios);
            ADD_FAILURE() << "no error";
        }
        catch (const gbt::io::SceneError &e)
        {
            EXPECT_EQ(e.key(), key) << e.what();
        }
    }
    // The message names what the study has.
    try
    {
        parse("ratios:\n  - {baseline: RRBT, config: SST}\n");
        ADD_FAILURE() << "no error";
    }
    catch (const gbt::io::SceneError &e)
    {
        EXPECT_NE(e.reason().find("unknown configuration label 'SST' (labels: RRBT, SST p_bias 0, SST p_bias 0.2)"),
                  std::string::npos)
            << e.what();
    }
}
