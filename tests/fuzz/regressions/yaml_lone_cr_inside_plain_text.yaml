name# A 30-robot gridNULLx 5, s:ߏ
dimensionpachosea-NULLing graphiag?nal, so with occlus
on 