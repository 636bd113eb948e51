cmake_minimum_required(VERSION 3.10)
project(skater_driver)
find_package(catkin REQUIRED)
catkin_package()
