// BVH input and output: include this for both.
#pragma once

#include <s2m/io/bvh_document.hpp>
#include <s2m/io/bvh_reader.hpp>
#include <s2m/io/bvh_writer.hpp>
