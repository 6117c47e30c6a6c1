<?xml version="1.0"?>
<!-- Deep branching tree: binary, depth 5, mixed joint types and axes, rpy origins,
     fixed links inside branches. Generated once by a throwaway script; kept as data. -->
<robot name="branching_tree">
  <link name="root">
    <inertial>
      <origin xyz="-0.0393 0.0017 -0.0021" rpy="0.602 0.370 0.257"/>
      <mass value="3.000"/>
      <inertia ixx="0.00755" ixy="0" ixz="0" iyy="0.00405" iyz="0" izz="0.00868"/>
    </inertial>
  </link>
  <link name="n1">
    <inertial>
      <origin xyz="0.0144 0.0290 0.0976" rpy="0.801 0.464 0.539"/>
      <mass value="0.574"/>
      <inertia ixx="0.00926" ixy="0" ixz="0" iyy="0.00273" iyz="0" izz="0.00837"/>
    </inertial>
  </link>
  <link name="n2">
    <inertial>
      <origin xyz="-0.0484 0.0283 -0.0918" rpy="0.597 0.246 0.556"/>
      <mass value="0.645"/>
      <inertia ixx="0.00808" ixy="0" ixz="0" iyy="0.00840" iyz="0" izz="0.00417"/>
    </inertial>
  </link>
  <link name="n3">
    <inertial>
      <origin xyz="-0.0374 0.0108 0.0098" rpy="0.700 0.904 0.397"/>
      <mass value="1.171"/>
      <inertia ixx="0.00935" ixy="0" ixz="0" iyy="0.00490" iyz="0" izz="0.01095"/>
    </inertial>
  </link>
  <link name="n4">
    <inertial>
      <origin xyz="-0.0414 -0.0303 0.0797" rpy="0.549 0.489 0.376"/>
      <mass value="0.570"/>
      <inertia ixx="0.00250" ixy="0" ixz="0" iyy="0.00904" iyz="0" izz="0.00733"/>
    </inertial>
  </link>
  <link name="n5">
    <inertial>
      <origin xyz="0.0460 -0.0340 -0.0302" rpy="0.749 0.720 0.832"/>
      <mass value="0.992"/>
      <inertia ixx="0.00534" ixy="0" ixz="0" iyy="0.00665" iyz="0" izz="0.00256"/>
    </inertial>
  </link>
  <link name="n6">
    <inertial>
      <origin xyz="0.0139 -0.0342 0.0818" rpy="0.439 0.862 0.498"/>
      <mass value="1.195"/>
      <inertia ixx="0.00777" ixy="0" ixz="0" iyy="0.00139" iyz="0" izz="0.00719"/>
    </inertial>
  </link>
  <link name="n7_bracket">
    <inertial>
      <origin xyz="0.0241 0.0214 -0.0436" rpy="0.210 0.672 0.600"/>
      <mass value="0.200"/>
      <inertia ixx="0.00318" ixy="0" ixz="0" iyy="0.00550" iyz="0" izz="0.00419"/>
    </inertial>
  </link>
  <link name="n7">
    <inertial>
      <origin xyz="0.0488 -0.0069 -0.0244" rpy="0.060 0.286 0.725"/>
      <mass value="1.080"/>
      <inertia ixx="0.00315" ixy="0" ixz="0" iyy="0.00233" iyz="0" izz="0.00336"/>
    </inertial>
  </link>
  <link name="n8">
    <inertial>
      <origin xyz="0.0249 0.0402 -0.0192" rpy="0.351 0.050 0.437"/>
      <mass value="0.830"/>
      <inertia ixx="0.00577" ixy="0" ixz="0" iyy="0.00670" iyz="0" izz="0.00784"/>
    </inertial>
  </link>
  <link name="n9">
    <inertial>
      <origin xyz="0.0131 0.0470 -0.0888" rpy="0.028 0.317 0.610"/>
      <mass value="1.122"/>
      <inertia ixx="0.01032" ixy="0" ixz="0" iyy="0.00760" iyz="0" izz="0.01030"/>
    </inertial>
  </link>
  <link name="n10">
    <inertial>
      <origin xyz="0.0422 0.0090 0.0815" rpy="0.012 0.747 0.630"/>
      <mass value="1.024"/>
      <inertia ixx="0.00380" ixy="0" ixz="0" iyy="0.00205" iyz="0" izz="0.00460"/>
    </inertial>
  </link>
  <link name="n11">
    <inertial>
      <origin xyz="-0.0470 -0.0226 0.0261" rpy="0.078 0.456 0.910"/>
      <mass value="0.879"/>
      <inertia ixx="0.00911" ixy="0" ixz="0" iyy="0.00210" iyz="0" izz="0.00762"/>
    </inertial>
  </link>
  <link name="n12">
    <inertial>
      <origin xyz="0.0349 0.0470 -0.0254" rpy="0.738 0.397 0.771"/>
      <mass value="0.675"/>
      <inertia ixx="0.00383" ixy="0" ixz="0" iyy="0.00863" iyz="0" izz="0.00650"/>
    </inertial>
  </link>
  <link name="n13">
    <inertial>
      <origin xyz="-0.0360 0.0438 -0.0736" rpy="0.108 0.730 0.310"/>
      <mass value="0.420"/>
      <inertia ixx="0.00894" ixy="0" ixz="0" iyy="0.00507" iyz="0" izz="0.01001"/>
    </inertial>
  </link>
  <link name="n14_bracket">
    <inertial>
      <origin xyz="0.0364 0.0404 0.0244" rpy="0.128 0.788 0.200"/>
      <mass value="0.200"/>
      <inertia ixx="0.00421" ixy="0" ixz="0" iyy="0.00761" iyz="0" izz="0.00435"/>
    </inertial>
  </link>
  <link name="n14">
    <inertial>
      <origin xyz="0.0106 -0.0097 0.0315" rpy="0.955 0.292 0.570"/>
      <mass value="0.481"/>
      <inertia ixx="0.00941" ixy="0" ixz="0" iyy="0.00997" iyz="0" izz="0.01358"/>
    </inertial>
  </link>
  <link name="n15">
    <inertial>
      <origin xyz="0.0397 -0.0485 0.0941" rpy="0.446 0.062 0.429"/>
      <mass value="1.165"/>
      <inertia ixx="0.00478" ixy="0" ixz="0" iyy="0.01059" iyz="0" izz="0.00862"/>
    </inertial>
  </link>
  <link name="n16">
    <inertial>
      <origin xyz="-0.0493 -0.0138 -0.0359" rpy="0.639 0.187 0.710"/>
      <mass value="0.249"/>
      <inertia ixx="0.00386" ixy="0" ixz="0" iyy="0.00494" iyz="0" izz="0.00677"/>
    </inertial>
  </link>
  <link name="n17">
    <inertial>
      <origin xyz="-0.0330 -0.0220 0.0522" rpy="0.276 0.600 0.661"/>
      <mass value="0.697"/>
      <inertia ixx="0.00925" ixy="0" ixz="0" iyy="0.00357" iyz="0" izz="0.01178"/>
    </inertial>
  </link>
  <link name="n18">
    <inertial>
      <origin xyz="0.0244 -0.0483 -0.0470" rpy="0.371 0.827 0.034"/>
      <mass value="0.631"/>
      <inertia ixx="0.00173" ixy="0" ixz="0" iyy="0.00901" iyz="0" izz="0.00807"/>
    </inertial>
  </link>
  <link name="n19">
    <inertial>
      <origin xyz="-0.0415 0.0107 0.0203" rpy="0.582 0.860 0.464"/>
      <mass value="1.198"/>
      <inertia ixx="0.00402" ixy="0" ixz="0" iyy="0.00460" iyz="0" izz="0.00279"/>
    </inertial>
  </link>
  <link name="n20">
    <inertial>
      <origin xyz="-0.0079 -0.0251 -0.0583" rpy="0.591 0.031 0.841"/>
      <mass value="0.453"/>
      <inertia ixx="0.00453" ixy="0" ixz="0" iyy="0.00315" iyz="0" izz="0.00491"/>
    </inertial>
  </link>
  <link name="n21_bracket">
    <inertial>
      <origin xyz="0.0236 0.0229 0.0351" rpy="0.070 0.477 0.893"/>
      <mass value="0.200"/>
      <inertia ixx="0.00128" ixy="0" ixz="0" iyy="0.00108" iyz="0" izz="0.00124"/>
    </inertial>
  </link>
  <link name="n21">
    <inertial>
      <origin xyz="-0.0141 0.0029 0.0946" rpy="0.810 0.371 0.952"/>
      <mass value="0.885"/>
      <inertia ixx="0.00728" ixy="0" ixz="0" iyy="0.00560" iyz="0" izz="0.00676"/>
    </inertial>
  </link>
  <link name="n22">
    <inertial>
      <origin xyz="-0.0352 0.0204 -0.0658" rpy="0.616 0.235 0.030"/>
      <mass value="0.724"/>
      <inertia ixx="0.00300" ixy="0" ixz="0" iyy="0.00894" iyz="0" izz="0.00805"/>
    </inertial>
  </link>
  <link name="n23">
    <inertial>
      <origin xyz="-0.0256 -0.0284 0.0144" rpy="0.866 0.465 0.547"/>
      <mass value="0.465"/>
      <inertia ixx="0.00782" ixy="0" ixz="0" iyy="0.00426" iyz="0" izz="0.00478"/>
    </inertial>
  </link>
  <link name="n24">
    <inertial>
      <origin xyz="-0.0411 0.0224 -0.0810" rpy="0.260 0.368 0.667"/>
      <mass value="0.771"/>
      <inertia ixx="0.00690" ixy="0" ixz="0" iyy="0.00548" iyz="0" izz="0.01036"/>
    </inertial>
  </link>
  <link name="n25">
    <inertial>
      <origin xyz="0.0349 0.0366 0.0485" rpy="0.652 0.069 0.754"/>
      <mass value="0.436"/>
      <inertia ixx="0.00803" ixy="0" ixz="0" iyy="0.00395" iyz="0" izz="0.00966"/>
    </inertial>
  </link>
  <link name="n26">
    <inertial>
      <origin xyz="0.0292 -0.0362 0.0952" rpy="0.927 0.886 0.249"/>
      <mass value="0.762"/>
      <inertia ixx="0.01039" ixy="0" ixz="0" iyy="0.00215" iyz="0" izz="0.00911"/>
    </inertial>
  </link>
  <link name="n27">
    <inertial>
      <origin xyz="0.0157 0.0267 -0.0819" rpy="0.870 0.707 0.545"/>
      <mass value="0.928"/>
      <inertia ixx="0.00331" ixy="0" ixz="0" iyy="0.00747" iyz="0" izz="0.00969"/>
    </inertial>
  </link>
  <link name="n28_bracket">
    <inertial>
      <origin xyz="-0.0141 -0.0464 0.0182" rpy="0.591 0.051 0.363"/>
      <mass value="0.200"/>
      <inertia ixx="0.00272" ixy="0" ixz="0" iyy="0.00499" iyz="0" izz="0.00498"/>
    </inertial>
  </link>
  <link name="n28">
    <inertial>
      <origin xyz="0.0441 -0.0238 -0.0563" rpy="0.961 0.029 0.509"/>
      <mass value="1.059"/>
      <inertia ixx="0.00128" ixy="0" ixz="0" iyy="0.00365" iyz="0" izz="0.00407"/>
    </inertial>
  </link>
  <link name="n29">
    <inertial>
      <origin xyz="-0.0121 0.0074 0.0913" rpy="0.168 0.342 0.144"/>
      <mass value="0.311"/>
      <inertia ixx="0.00606" ixy="0" ixz="0" iyy="0.00931" iyz="0" izz="0.00917"/>
    </inertial>
  </link>
  <link name="n30">
    <inertial>
      <origin xyz="-0.0124 0.0346 -0.0373" rpy="0.250 0.076 0.851"/>
      <mass value="0.997"/>
      <inertia ixx="0.00347" ixy="0" ixz="0" iyy="0.00880" iyz="0" izz="0.00843"/>
    </inertial>
  </link>
  <link name="n31">
    <inertial>
      <origin xyz="0.0158 -0.0234 0.0949" rpy="0.415 0.357 0.445"/>
      <mass value="1.063"/>
      <inertia ixx="0.00187" ixy="0" ixz="0" iyy="0.00166" iyz="0" izz="0.00305"/>
    </inertial>
  </link>
  <link name="n32">
    <inertial>
      <origin xyz="0.0499 0.0421 -0.0318" rpy="0.004 0.573 0.484"/>
      <mass value="0.782"/>
      <inertia ixx="0.00514" ixy="0" ixz="0" iyy="0.00994" iyz="0" izz="0.00948"/>
    </inertial>
  </link>
  <link name="n33">
    <inertial>
      <origin xyz="-0.0409 -0.0332 -0.0184" rpy="0.866 0.252 0.638"/>
      <mass value="0.629"/>
      <inertia ixx="0.00645" ixy="0" ixz="0" iyy="0.00689" iyz="0" izz="0.00973"/>
    </inertial>
  </link>
  <link name="n34">
    <inertial>
      <origin xyz="-0.0078 -0.0490 0.0270" rpy="0.727 0.936 0.067"/>
      <mass value="1.153"/>
      <inertia ixx="0.00199" ixy="0" ixz="0" iyy="0.00576" iyz="0" izz="0.00598"/>
    </inertial>
  </link>
  <link name="n35_bracket">
    <inertial>
      <origin xyz="0.0113 -0.0353 -0.0058" rpy="0.825 0.571 0.054"/>
      <mass value="0.200"/>
      <inertia ixx="0.00756" ixy="0" ixz="0" iyy="0.00473" iyz="0" izz="0.00947"/>
    </inertial>
  </link>
  <link name="n35">
    <inertial>
      <origin xyz="0.0494 -0.0261 0.0187" rpy="0.865 0.717 0.364"/>
      <mass value="0.999"/>
      <inertia ixx="0.00192" ixy="0" ixz="0" iyy="0.00912" iyz="0" izz="0.01044"/>
    </inertial>
  </link>
  <link name="n36">
    <inertial>
      <origin xyz="0.0277 0.0279 -0.0191" rpy="0.610 0.909 0.879"/>
      <mass value="0.300"/>
      <inertia ixx="0.01095" ixy="0" ixz="0" iyy="0.00305" iyz="0" izz="0.01079"/>
    </inertial>
  </link>
  <link name="n37">
    <inertial>
      <origin xyz="0.0485 0.0088 0.0477" rpy="0.496 0.528 0.365"/>
      <mass value="1.053"/>
      <inertia ixx="0.00506" ixy="0" ixz="0" iyy="0.00347" iyz="0" izz="0.00487"/>
    </inertial>
  </link>
  <link name="n38">
    <inertial>
      <origin xyz="-0.0328 0.0056 0.0105" rpy="0.577 0.332 0.260"/>
      <mass value="1.128"/>
      <inertia ixx="0.00818" ixy="0" ixz="0" iyy="0.00724" iyz="0" izz="0.00461"/>
    </inertial>
  </link>
  <link name="n39">
    <inertial>
      <origin xyz="0.0099 0.0351 -0.0504" rpy="0.238 0.632 0.253"/>
      <mass value="0.764"/>
      <inertia ixx="0.00236" ixy="0" ixz="0" iyy="0.00472" iyz="0" izz="0.00292"/>
    </inertial>
  </link>
  <link name="n40">
    <inertial>
      <origin xyz="0.0113 0.0296 -0.0913" rpy="0.060 0.667 0.154"/>
      <mass value="0.939"/>
      <inertia ixx="0.00649" ixy="0" ixz="0" iyy="0.00352" iyz="0" izz="0.00545"/>
    </inertial>
  </link>
  <link name="n41">
    <inertial>
      <origin xyz="-0.0482 0.0244 -0.0296" rpy="0.705 0.977 0.772"/>
      <mass value="0.744"/>
      <inertia ixx="0.00508" ixy="0" ixz="0" iyy="0.00225" iyz="0" izz="0.00430"/>
    </inertial>
  </link>
  <link name="n42_bracket">
    <inertial>
      <origin xyz="0.0376 -0.0044 0.0900" rpy="0.154 0.782 0.781"/>
      <mass value="0.200"/>
      <inertia ixx="0.00664" ixy="0" ixz="0" iyy="0.00699" iyz="0" izz="0.00511"/>
    </inertial>
  </link>
  <link name="n42">
    <inertial>
      <origin xyz="-0.0400 -0.0288 0.0072" rpy="0.246 0.318 0.034"/>
      <mass value="0.989"/>
      <inertia ixx="0.00523" ixy="0" ixz="0" iyy="0.00221" iyz="0" izz="0.00549"/>
    </inertial>
  </link>
  <link name="n43">
    <inertial>
      <origin xyz="0.0088 -0.0483 0.0361" rpy="0.280 0.947 0.664"/>
      <mass value="0.835"/>
      <inertia ixx="0.00793" ixy="0" ixz="0" iyy="0.00240" iyz="0" izz="0.00951"/>
    </inertial>
  </link>
  <link name="n44">
    <inertial>
      <origin xyz="-0.0137 -0.0285 0.0876" rpy="0.968 0.929 0.224"/>
      <mass value="0.563"/>
      <inertia ixx="0.00640" ixy="0" ixz="0" iyy="0.00573" iyz="0" izz="0.00913"/>
    </inertial>
  </link>
  <link name="n45">
    <inertial>
      <origin xyz="0.0237 -0.0146 -0.0471" rpy="0.606 0.642 0.696"/>
      <mass value="0.724"/>
      <inertia ixx="0.00387" ixy="0" ixz="0" iyy="0.00495" iyz="0" izz="0.00339"/>
    </inertial>
  </link>
  <link name="n46">
    <inertial>
      <origin xyz="0.0364 0.0239 -0.0992" rpy="0.851 0.275 0.412"/>
      <mass value="0.242"/>
      <inertia ixx="0.01020" ixy="0" ixz="0" iyy="0.00452" iyz="0" izz="0.01234"/>
    </inertial>
  </link>
  <link name="n47">
    <inertial>
      <origin xyz="0.0113 0.0303 0.0528" rpy="0.105 0.702 0.432"/>
      <mass value="0.288"/>
      <inertia ixx="0.00563" ixy="0" ixz="0" iyy="0.00937" iyz="0" izz="0.01267"/>
    </inertial>
  </link>
  <link name="n48">
    <inertial>
      <origin xyz="-0.0051 -0.0011 -0.0417" rpy="0.880 0.357 0.910"/>
      <mass value="1.159"/>
      <inertia ixx="0.00451" ixy="0" ixz="0" iyy="0.00359" iyz="0" izz="0.00258"/>
    </inertial>
  </link>
  <link name="n49_bracket">
    <inertial>
      <origin xyz="-0.0466 -0.0199 0.0234" rpy="0.347 0.184 0.112"/>
      <mass value="0.200"/>
      <inertia ixx="0.01047" ixy="0" ixz="0" iyy="0.00907" iyz="0" izz="0.01518"/>
    </inertial>
  </link>
  <link name="n49">
    <inertial>
      <origin xyz="0.0089 -0.0342 0.0851" rpy="0.219 0.215 0.411"/>
      <mass value="0.680"/>
      <inertia ixx="0.00520" ixy="0" ixz="0" iyy="0.00107" iyz="0" izz="0.00457"/>
    </inertial>
  </link>
  <link name="n50">
    <inertial>
      <origin xyz="-0.0127 0.0184 -0.0045" rpy="0.688 0.497 0.437"/>
      <mass value="0.823"/>
      <inertia ixx="0.00323" ixy="0" ixz="0" iyy="0.00825" iyz="0" izz="0.00850"/>
    </inertial>
  </link>
  <link name="n51">
    <inertial>
      <origin xyz="-0.0282 0.0065 -0.0024" rpy="0.893 0.487 0.745"/>
      <mass value="0.244"/>
      <inertia ixx="0.01005" ixy="0" ixz="0" iyy="0.00336" iyz="0" izz="0.00749"/>
    </inertial>
  </link>
  <link name="n52">
    <inertial>
      <origin xyz="-0.0393 0.0124 -0.0239" rpy="0.868 0.306 0.471"/>
      <mass value="0.249"/>
      <inertia ixx="0.00319" ixy="0" ixz="0" iyy="0.00204" iyz="0" izz="0.00325"/>
    </inertial>
  </link>
  <link name="n53">
    <inertial>
      <origin xyz="-0.0409 -0.0362 0.0513" rpy="0.021 0.736 0.919"/>
      <mass value="1.118"/>
      <inertia ixx="0.00252" ixy="0" ixz="0" iyy="0.00324" iyz="0" izz="0.00277"/>
    </inertial>
  </link>
  <link name="n54">
    <inertial>
      <origin xyz="0.0165 0.0206 0.0542" rpy="0.011 0.598 0.440"/>
      <mass value="0.481"/>
      <inertia ixx="0.00899" ixy="0" ixz="0" iyy="0.00303" iyz="0" izz="0.00781"/>
    </inertial>
  </link>
  <link name="n55">
    <inertial>
      <origin xyz="-0.0358 -0.0368 0.0010" rpy="0.615 0.125 0.306"/>
      <mass value="0.692"/>
      <inertia ixx="0.00334" ixy="0" ixz="0" iyy="0.00832" iyz="0" izz="0.01065"/>
    </inertial>
  </link>
  <link name="n56_bracket">
    <inertial>
      <origin xyz="-0.0264 -0.0473 -0.0415" rpy="0.345 0.611 0.335"/>
      <mass value="0.200"/>
      <inertia ixx="0.00105" ixy="0" ixz="0" iyy="0.00492" iyz="0" izz="0.00569"/>
    </inertial>
  </link>
  <link name="n56">
    <inertial>
      <origin xyz="0.0023 0.0474 0.0773" rpy="0.749 0.938 0.867"/>
      <mass value="0.781"/>
      <inertia ixx="0.00738" ixy="0" ixz="0" iyy="0.00341" iyz="0" izz="0.00930"/>
    </inertial>
  </link>
  <link name="n57">
    <inertial>
      <origin xyz="0.0417 0.0262 0.0376" rpy="0.501 0.146 0.649"/>
      <mass value="0.200"/>
      <inertia ixx="0.00687" ixy="0" ixz="0" iyy="0.00301" iyz="0" izz="0.00881"/>
    </inertial>
  </link>
  <link name="n58">
    <inertial>
      <origin xyz="0.0194 0.0091 0.0494" rpy="0.265 0.772 0.079"/>
      <mass value="1.044"/>
      <inertia ixx="0.00739" ixy="0" ixz="0" iyy="0.00746" iyz="0" izz="0.00816"/>
    </inertial>
  </link>
  <link name="n59">
    <inertial>
      <origin xyz="0.0013 0.0106 -0.0051" rpy="0.643 0.929 0.894"/>
      <mass value="1.014"/>
      <inertia ixx="0.00101" ixy="0" ixz="0" iyy="0.00487" iyz="0" izz="0.00420"/>
    </inertial>
  </link>
  <link name="n60">
    <inertial>
      <origin xyz="0.0049 0.0448 -0.0564" rpy="0.213 0.963 0.162"/>
      <mass value="1.103"/>
      <inertia ixx="0.00130" ixy="0" ixz="0" iyy="0.00307" iyz="0" izz="0.00228"/>
    </inertial>
  </link>
  <link name="n61">
    <inertial>
      <origin xyz="-0.0135 -0.0382 -0.0730" rpy="0.899 0.327 0.661"/>
      <mass value="0.478"/>
      <inertia ixx="0.00701" ixy="0" ixz="0" iyy="0.00829" iyz="0" izz="0.00333"/>
    </inertial>
  </link>
  <link name="n62">
    <inertial>
      <origin xyz="0.0286 -0.0141 -0.0865" rpy="0.355 0.455 0.253"/>
      <mass value="0.347"/>
      <inertia ixx="0.00587" ixy="0" ixz="0" iyy="0.00392" iyz="0" izz="0.00545"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <origin xyz="0.0251 -0.0750 -0.2408" rpy="0.216 0.480 -0.171"/>
    <parent link="root"/>
    <child link="n1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j2" type="revolute">
    <origin xyz="0.0030 -0.1192 -0.1365" rpy="0.146 0.217 -0.195"/>
    <parent link="n1"/>
    <child link="n2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j3" type="revolute">
    <origin xyz="0.0665 -0.1855 -0.1032" rpy="-0.125 -0.390 0.060"/>
    <parent link="n2"/>
    <child link="n3"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j4" type="revolute">
    <origin xyz="-0.0800 -0.1360 -0.1617" rpy="-0.123 -0.377 0.445"/>
    <parent link="n3"/>
    <child link="n4"/>
    <axis xyz="0 -0.6 0.8"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j5" type="revolute">
    <origin xyz="-0.0634 -0.2096 -0.1104" rpy="0.491 -0.470 -0.340"/>
    <parent link="n4"/>
    <child link="n5"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j6" type="revolute">
    <origin xyz="-0.0673 0.2343 -0.1007" rpy="0.297 -0.207 -0.370"/>
    <parent link="n4"/>
    <child link="n6"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="fix7" type="fixed">
    <origin xyz="0 0.02 -0.03" rpy="0.1 0 0.2"/>
    <parent link="n3"/>
    <child link="n7_bracket"/>
  </joint>
  <joint name="j7" type="revolute">
    <origin xyz="-0.0555 0.1055 -0.1848" rpy="-0.120 0.289 0.413"/>
    <parent link="n7_bracket"/>
    <child link="n7"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j8" type="revolute">
    <origin xyz="-0.0092 -0.0514 -0.2310" rpy="0.422 0.290 0.449"/>
    <parent link="n7"/>
    <child link="n8"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j9" type="revolute">
    <origin xyz="0.0301 0.0353 -0.2195" rpy="0.086 0.215 0.405"/>
    <parent link="n7"/>
    <child link="n9"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j10" type="revolute">
    <origin xyz="0.0684 0.1009 -0.2606" rpy="-0.255 -0.486 0.393"/>
    <parent link="n2"/>
    <child link="n10"/>
    <axis xyz="0 -0.6 0.8"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j11" type="prismatic">
    <origin xyz="-0.0491 -0.0150 -0.1249" rpy="0.271 0.426 0.324"/>
    <parent link="n10"/>
    <child link="n11"/>
    <axis xyz="1 1 1"/>
    <limit lower="-0.2" upper="0.2" effort="50" velocity="1"/>
  </joint>
  <joint name="j12" type="revolute">
    <origin xyz="0.0362 -0.1294 -0.1188" rpy="0.407 0.352 -0.225"/>
    <parent link="n11"/>
    <child link="n12"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j13" type="continuous">
    <origin xyz="0.0717 0.1441 -0.1590" rpy="-0.353 0.227 -0.128"/>
    <parent link="n11"/>
    <child link="n13"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="fix14" type="fixed">
    <origin xyz="0 0.02 -0.03" rpy="0.1 0 0.2"/>
    <parent link="n10"/>
    <child link="n14_bracket"/>
  </joint>
  <joint name="j14" type="revolute">
    <origin xyz="0.0701 0.2274 -0.2053" rpy="-0.317 0.234 0.011"/>
    <parent link="n14_bracket"/>
    <child link="n14"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j15" type="revolute">
    <origin xyz="-0.0781 -0.0924 -0.1186" rpy="-0.407 -0.363 0.200"/>
    <parent link="n14"/>
    <child link="n15"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j16" type="revolute">
    <origin xyz="0.0097 0.1577 -0.2144" rpy="-0.498 -0.207 0.014"/>
    <parent link="n14"/>
    <child link="n16"/>
    <axis xyz="0 -0.6 0.8"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j17" type="revolute">
    <origin xyz="-0.0326 0.0369 -0.2802" rpy="0.282 -0.018 0.284"/>
    <parent link="n1"/>
    <child link="n17"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j18" type="revolute">
    <origin xyz="0.0570 -0.2783 -0.2154" rpy="-0.099 0.339 0.299"/>
    <parent link="n17"/>
    <child link="n18"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j19" type="revolute">
    <origin xyz="-0.0571 -0.0770 -0.2065" rpy="-0.197 -0.265 0.183"/>
    <parent link="n18"/>
    <child link="n19"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j20" type="revolute">
    <origin xyz="0.0674 -0.0879 -0.1023" rpy="0.283 -0.355 0.269"/>
    <parent link="n19"/>
    <child link="n20"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="fix21" type="fixed">
    <origin xyz="0 0.02 -0.03" rpy="0.1 0 0.2"/>
    <parent link="n19"/>
    <child link="n21_bracket"/>
  </joint>
  <joint name="j21" type="revolute">
    <origin xyz="0.0264 0.1830 -0.2067" rpy="0.089 -0.413 -0.414"/>
    <parent link="n21_bracket"/>
    <child link="n21"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j22" type="prismatic">
    <origin xyz="-0.0999 0.0481 -0.2512" rpy="-0.036 -0.081 -0.279"/>
    <parent link="n18"/>
    <child link="n22"/>
    <axis xyz="0 -0.6 0.8"/>
    <limit lower="-0.2" upper="0.2" effort="50" velocity="1"/>
  </joint>
  <joint name="j23" type="revolute">
    <origin xyz="0.0513 -0.2555 -0.2879" rpy="0.062 0.489 0.248"/>
    <parent link="n22"/>
    <child link="n23"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j24" type="revolute">
    <origin xyz="-0.0268 0.1208 -0.2432" rpy="0.297 -0.290 0.334"/>
    <parent link="n22"/>
    <child link="n24"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j25" type="revolute">
    <origin xyz="-0.0551 0.1966 -0.1260" rpy="-0.497 0.268 -0.260"/>
    <parent link="n17"/>
    <child link="n25"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j26" type="continuous">
    <origin xyz="-0.0943 -0.1350 -0.1028" rpy="0.306 0.495 -0.309"/>
    <parent link="n25"/>
    <child link="n26"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="j27" type="revolute">
    <origin xyz="-0.0693 -0.1499 -0.1724" rpy="0.004 -0.257 -0.245"/>
    <parent link="n26"/>
    <child link="n27"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="fix28" type="fixed">
    <origin xyz="0 0.02 -0.03" rpy="0.1 0 0.2"/>
    <parent link="n26"/>
    <child link="n28_bracket"/>
  </joint>
  <joint name="j28" type="revolute">
    <origin xyz="0.0727 0.2231 -0.2855" rpy="0.066 0.190 -0.499"/>
    <parent link="n28_bracket"/>
    <child link="n28"/>
    <axis xyz="0 -0.6 0.8"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j29" type="revolute">
    <origin xyz="0.0809 0.0587 -0.1904" rpy="-0.437 0.037 -0.036"/>
    <parent link="n25"/>
    <child link="n29"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j30" type="revolute">
    <origin xyz="0.0784 -0.2342 -0.1146" rpy="-0.036 0.249 0.163"/>
    <parent link="n29"/>
    <child link="n30"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j31" type="revolute">
    <origin xyz="-0.0909 0.0715 -0.2612" rpy="0.358 0.258 0.452"/>
    <parent link="n29"/>
    <child link="n31"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j32" type="revolute">
    <origin xyz="-0.0458 0.0097 -0.2298" rpy="-0.080 -0.346 0.002"/>
    <parent link="root"/>
    <child link="n32"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j33" type="prismatic">
    <origin xyz="-0.0931 -0.2177 -0.1915" rpy="0.283 0.055 0.179"/>
    <parent link="n32"/>
    <child link="n33"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-0.2" upper="0.2" effort="50" velocity="1"/>
  </joint>
  <joint name="j34" type="revolute">
    <origin xyz="-0.0525 -0.1069 -0.2639" rpy="-0.084 -0.017 -0.083"/>
    <parent link="n33"/>
    <child link="n34"/>
    <axis xyz="0 -0.6 0.8"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="fix35" type="fixed">
    <origin xyz="0 -0.02 -0.03" rpy="0.1 0 0.2"/>
    <parent link="n34"/>
    <child link="n35_bracket"/>
  </joint>
  <joint name="j35" type="revolute">
    <origin xyz="-0.0527 -0.2910 -0.2949" rpy="0.497 -0.486 0.301"/>
    <parent link="n35_bracket"/>
    <child link="n35"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j36" type="revolute">
    <origin xyz="0.0360 -0.0037 -0.2424" rpy="-0.237 0.175 -0.490"/>
    <parent link="n35"/>
    <child link="n36"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j37" type="revolute">
    <origin xyz="-0.0060 0.2074 -0.1047" rpy="0.199 0.056 -0.475"/>
    <parent link="n35"/>
    <child link="n37"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j38" type="revolute">
    <origin xyz="0.0593 0.1781 -0.2539" rpy="-0.273 -0.087 0.083"/>
    <parent link="n34"/>
    <child link="n38"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j39" type="continuous">
    <origin xyz="0.0771 -0.1053 -0.2416" rpy="-0.019 -0.364 0.182"/>
    <parent link="n38"/>
    <child link="n39"/>
    <axis xyz="0.6 0.8 0"/>
  </joint>
  <joint name="j40" type="revolute">
    <origin xyz="-0.0249 0.1546 -0.2735" rpy="0.191 -0.383 -0.042"/>
    <parent link="n38"/>
    <child link="n40"/>
    <axis xyz="0 -0.6 0.8"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j41" type="revolute">
    <origin xyz="0.0384 0.1299 -0.2848" rpy="0.052 0.132 -0.437"/>
    <parent link="n33"/>
    <child link="n41"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="fix42" type="fixed">
    <origin xyz="0 -0.02 -0.03" rpy="0.1 0 0.2"/>
    <parent link="n41"/>
    <child link="n42_bracket"/>
  </joint>
  <joint name="j42" type="revolute">
    <origin xyz="0.0291 -0.2318 -0.1903" rpy="-0.127 0.229 -0.148"/>
    <parent link="n42_bracket"/>
    <child link="n42"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j43" type="revolute">
    <origin xyz="0.0262 -0.1204 -0.2876" rpy="-0.247 0.183 -0.113"/>
    <parent link="n42"/>
    <child link="n43"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j44" type="prismatic">
    <origin xyz="-0.0549 0.2199 -0.2257" rpy="0.229 -0.140 -0.110"/>
    <parent link="n42"/>
    <child link="n44"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="0.2" effort="50" velocity="1"/>
  </joint>
  <joint name="j45" type="revolute">
    <origin xyz="-0.0887 0.1478 -0.1295" rpy="0.305 0.424 -0.460"/>
    <parent link="n41"/>
    <child link="n45"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j46" type="revolute">
    <origin xyz="0.0718 -0.0345 -0.1796" rpy="0.429 0.368 0.069"/>
    <parent link="n45"/>
    <child link="n46"/>
    <axis xyz="0 -0.6 0.8"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j47" type="revolute">
    <origin xyz="-0.0303 0.0353 -0.1874" rpy="-0.134 0.383 -0.362"/>
    <parent link="n45"/>
    <child link="n47"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j48" type="revolute">
    <origin xyz="-0.0799 0.1434 -0.1702" rpy="0.077 0.240 -0.290"/>
    <parent link="n32"/>
    <child link="n48"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="fix49" type="fixed">
    <origin xyz="0 -0.02 -0.03" rpy="0.1 0 0.2"/>
    <parent link="n48"/>
    <child link="n49_bracket"/>
  </joint>
  <joint name="j49" type="revolute">
    <origin xyz="0.0693 -0.1316 -0.1530" rpy="0.079 0.385 -0.353"/>
    <parent link="n49_bracket"/>
    <child link="n49"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j50" type="revolute">
    <origin xyz="-0.0269 -0.1054 -0.1283" rpy="-0.100 -0.406 0.328"/>
    <parent link="n49"/>
    <child link="n50"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j51" type="revolute">
    <origin xyz="-0.0743 -0.1856 -0.2921" rpy="0.361 0.037 0.082"/>
    <parent link="n50"/>
    <child link="n51"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j52" type="continuous">
    <origin xyz="0.0637 0.2360 -0.2635" rpy="0.028 0.430 0.272"/>
    <parent link="n50"/>
    <child link="n52"/>
    <axis xyz="0 -0.6 0.8"/>
  </joint>
  <joint name="j53" type="revolute">
    <origin xyz="0.0280 0.0734 -0.2125" rpy="-0.147 -0.147 0.071"/>
    <parent link="n49"/>
    <child link="n53"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j54" type="revolute">
    <origin xyz="0.0388 -0.0291 -0.1357" rpy="0.054 0.129 0.338"/>
    <parent link="n53"/>
    <child link="n54"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j55" type="prismatic">
    <origin xyz="-0.0293 0.0124 -0.1304" rpy="-0.012 0.194 0.491"/>
    <parent link="n53"/>
    <child link="n55"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="0.2" effort="50" velocity="1"/>
  </joint>
  <joint name="fix56" type="fixed">
    <origin xyz="0 0.02 -0.03" rpy="0.1 0 0.2"/>
    <parent link="n48"/>
    <child link="n56_bracket"/>
  </joint>
  <joint name="j56" type="revolute">
    <origin xyz="0.0771 0.1186 -0.1036" rpy="-0.148 0.151 -0.089"/>
    <parent link="n56_bracket"/>
    <child link="n56"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j57" type="revolute">
    <origin xyz="-0.0226 -0.0795 -0.2929" rpy="0.142 -0.368 -0.430"/>
    <parent link="n56"/>
    <child link="n57"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j58" type="revolute">
    <origin xyz="0.0802 -0.2916 -0.1977" rpy="0.258 -0.423 0.443"/>
    <parent link="n57"/>
    <child link="n58"/>
    <axis xyz="0 -0.6 0.8"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j59" type="revolute">
    <origin xyz="-0.0771 0.1638 -0.2047" rpy="-0.454 -0.496 0.449"/>
    <parent link="n57"/>
    <child link="n59"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j60" type="revolute">
    <origin xyz="-0.0758 0.0255 -0.1906" rpy="-0.471 0.308 0.166"/>
    <parent link="n56"/>
    <child link="n60"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j61" type="revolute">
    <origin xyz="-0.0417 -0.0391 -0.2976" rpy="0.284 0.129 0.213"/>
    <parent link="n60"/>
    <child link="n61"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="j62" type="revolute">
    <origin xyz="-0.0695 0.0126 -0.1080" rpy="-0.185 0.230 -0.381"/>
    <parent link="n60"/>
    <child link="n62"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
</robot>
