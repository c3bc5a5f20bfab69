#include "motion_json.hpp"

namespace anechoic {

using json_read::FieldError;
using nlohmann::json;

void to_json(json& j, const Joint& joint) {
    std::vector<std::string> channels;
    for (ChannelType c : joint.channels) channels.push_back(channelName(c));
    j = {{"name", joint.name},
         {"parent", joint.parent},
         {"offset", json_read::vectorJson(joint.offset)},
         {"channels", channels}};
}

void from_json(const json& j, Joint& joint) {
    joint.name = json_read::text(json_read::field(j, "name", ""), "name");
    joint.parent = json_read::integer(json_read::field(j, "parent", ""), "parent", -1);
    joint.offset = json_read::vector(json_read::field(j, "offset", ""), "offset", 3);
    joint.channels.clear();
    for (const std::string& name : json_read::strings(json_read::field(j, "channels", ""), "channels")) {
        int type = 0;
        while (type < 6 && name != channelName(static_cast<ChannelType>(type))) ++type;
        if (type == 6) throw FieldError("channels", "has an unknown channel '" + name + "'");
        joint.channels.push_back(static_cast<ChannelType>(type));
    }
}

void to_json(json& j, const EndSite& site) {
    j = {{"parent", site.parent}, {"offset", json_read::vectorJson(site.offset)}};
}

void from_json(const json& j, EndSite& site) {
    site.parent = json_read::integer(json_read::field(j, "parent", ""), "parent", 0);
    site.offset = json_read::vector(json_read::field(j, "offset", ""), "offset", 3);
}

Motion skeletonFromJson(const json& joints, const json& endSites) {
    if (!joints.is_array() || joints.empty()) throw FieldError("joints", "must be a non-empty array");
    if (!endSites.is_array()) throw FieldError("endSites", "is not an array");
    Motion m;
    for (std::size_t i = 0; i < joints.size(); ++i) {
        const std::string where = json_read::indexPath("joints", i);
        Joint joint = json_read::read<Joint>(joints[i], where);
        if (joint.parent >= static_cast<int>(i)) throw FieldError(where + ".parent", "must be -1 or an earlier joint");
        joint.firstChannel = m.channelCount;
        m.channelCount += static_cast<int>(joint.channels.size());
        m.joints.push_back(joint);
    }
    for (std::size_t i = 0; i < endSites.size(); ++i) {
        const std::string where = json_read::indexPath("endSites", i);
        const EndSite site = json_read::read<EndSite>(endSites[i], where);
        if (site.parent >= static_cast<int>(joints.size())) throw FieldError(where + ".parent", "is not a joint");
        m.endSites.push_back(site);
    }
    return m;
}

}  // namespace anechoic
