# pickline_widgets: Qt 6 widgets that take and emit core structs. They draw; they never plan.
# Heavy headers (Qt Charts, VTK) stay in the .cpp files behind pimpl.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Charts Svg OpenGL)
# VTK renders the 3D views through vtkGenericOpenGLRenderWindow into a native Qt 6 QOpenGLWindow
# (view3d/VtkGlHost; Debian's VTK::GUISupportQt is Qt 5: never link it). Components listed on purpose.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonTransforms FiltersCore
  FiltersGeneral FiltersSources RenderingCore RenderingOpenGL2 RenderingFreeType InteractionStyle RenderingUI
  RenderingAnnotation)
set(CMAKE_AUTOMOC ON)

# src/ holds the public widgets' .cpp files; src/profile and src/workspace their internal parts
# (plot view, overlays, segmentation bar; one painter per workspace layer).
file(GLOB_RECURSE pickline_widgets_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/include/pickline/widgets/*.h)

add_library(pickline_widgets STATIC ${pickline_widgets_sources})
add_library(pickline::widgets ALIAS pickline_widgets)
target_include_directories(pickline_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pickline_widgets
  PUBLIC pickline::core Qt6::Core Qt6::Gui Qt6::Widgets Qt6::OpenGL
  PRIVATE Qt6::Charts Qt6::Svg ${VTK_LIBRARIES} pickline::vision pickline::warnings)
vtk_module_autoinit(TARGETS pickline_widgets MODULES ${VTK_LIBRARIES})
