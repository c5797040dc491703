<mujoco model="humsynth_scene">
  <!-- humsynth's scene around an avatar written by mjcf_export: a floor, lights and a sky. The
       avatar brings its own camera "track" that follows its centre of mass. Open with
       mujoco-simulate scene.xml (the avatar file beside it). -->
  <include file="avatar.xml"/>

  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
    <global azimuth="150" elevation="-20" offwidth="1280" offheight="720"/>
    <quality shadowsize="4096"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.45 0.6 0.8" rgb2="0.05 0.1 0.2"
             width="512" height="512"/>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.25 0.3 0.35"
             rgb2="0.35 0.4 0.45" mark="edge" markrgb="0.6 0.6 0.6" width="512" height="512"/>
    <material name="floor" texture="checker" texrepeat="1 1" texuniform="true"
              reflectance="0.1"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 6" dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6"
           castshadow="true"/>
    <light name="fill" pos="3 -3 4" dir="-1 1 -1" diffuse="0.3 0.3 0.3" castshadow="false"/>
    <!-- The capture's floor is z = 0 (DESIGN.md: world Z up). contype 1 meets the avatar's
         conaffinity 1; the avatar's own geoms have contype 0, so they never meet each other. -->
    <geom name="floor" type="plane" size="0 0 0.05" material="floor" contype="1"
          conaffinity="1"/>
  </worldbody>
</mujoco>
