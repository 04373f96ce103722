// The built-in story (interfaces.md, "The default story"): the paper's Figure 1 text, completed.
#pragma once

#include <string_view>

namespace s2m::schedule {

inline constexpr std::string_view default_story =
    "The sun was shining brightly, casting a warm glow over the quiet residential quarter. The air was filled "
    "with the sounds of birds chirping and leaves rustling in the gentle breeze. We decided to start our day by "
    "dancing in front of the modest buildings, moving to the beat of our favorite songs. As we danced, we felt "
    "the energy of the neighborhood pulsing through us. After a while, we continued to dance around the trees, "
    "feeling the cool breeze on our faces as we moved. It was a refreshing break from the quietness of the "
    "residential quarter, and we felt invigorated by the fresh air and natural beauty around us. As our stomachs "
    "began to growl, we spotted a food cart selling hot dogs. We ran over to the food cart and waved to the "
    "vendor. After eating, we bowed to thank him, then walked slowly back to the modest buildings, where we "
    "waved goodbye to our friends with both hands.";

}  // namespace s2m::schedule
